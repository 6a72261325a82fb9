"""Shared fixtures of the Python API tests (run by CTest: tests/python.cmake)."""
import copy
import json
import os
import pathlib
import subprocess

import pytest

SCENES = pathlib.Path(os.environ.get("REARRANGE_SCENES", pathlib.Path(__file__).resolve().parents[2] / "scenes"))


def load(name):
    with open(SCENES / name) as f:
        return json.load(f)


@pytest.fixture
def swap4():
    return load("swap4.json")


@pytest.fixture
def swap4_plan():
    return load("swap4.plan.json")


@pytest.fixture
def default_scene():
    return load("default.json")


@pytest.fixture
def fig3():
    return load("lattice/fig3-1x8.json")


@pytest.fixture
def fig3_plan():
    return load("lattice/fig3-1x8.plan.json")


def without_times(plan):
    """A plan without the fields that measure time (README: conventions)."""
    p = copy.deepcopy(plan)
    stats = p.get("stats", {})
    for k in ("planning_time_s", "time_to_first_s", "time_to_best_s"):
        stats.pop(k, None)
    stats["trace"] = [[it, cost] for _, it, cost in stats.get("trace", [])]
    return p


def cli_json(tmp_path, *args, **inputs):
    """The command's JSON output for args, each input dict written to tmp_path/NAME.json and
    named in args as {NAME}; None when REARRANGE_CLI is not set (the test then checks the module
    alone)."""
    cli = os.environ.get("REARRANGE_CLI")
    if not cli:
        return None
    paths = {}
    for name, value in inputs.items():
        paths[name] = tmp_path / f"{name}.json"
        paths[name].write_text(json.dumps(value))
    argv = [cli] + [a.format(**paths) for a in args]
    return json.loads(subprocess.run(argv, capture_output=True, text=True).stdout)


def same_report(mine, theirs):
    """Simulation reports are byte-identical on a rerun except wall_time_s."""
    if theirs is not None:
        mine, theirs = dict(mine), dict(theirs)
        mine.pop("wall_time_s")
        theirs.pop("wall_time_s")
        assert mine == theirs
