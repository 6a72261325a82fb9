"""rearrange.bench: experiment specs run from Python as `rearrange bench` runs them (the same rows,
resumable logs, shards and their merge, relative limits from a reference log), bad input as
ValueError with the command's message and no log written, and Ctrl-C stopping the sweep cleanly."""
import json
import os
import signal
import subprocess
import threading
import time

import pytest

import rearrange

TIMING = ("time_to_first_s", "time_to_best_s", "planning_time_s", "trace_s", "peak_rss_mib")

# 1D lattices under iteration budgets: 6 deterministic runs in well under a second
LATTICE = {
    "name": "py-lattice", "family": "lattice", "base_seed": 11,
    "planners": [{"planner": "single"}, {"label": "DP", "planner": "dp"},
                 {"label": "MCTS", "planner": "mcts", "options": {"max_iterations": 40}}],
    "dimensions": [1], "n": [6], "buffers": [2], "costs": [[1, 1]],
    "instances": 2, "time_limit_s": [20], "iterations": 40, "runs": 1,
    "sizes": {"tiny": {"instances": 1}},
}

# the reference ORLA* and STRAP at 1x and 4x its mean time: 2 + 4 runs
RELATIVE = {
    "name": "py-relative", "family": "tabletop", "base_seed": 5,
    "planners": [{"label": "ORLA*", "planner": "orla"}, {"planner": "strap"}],
    "robots": ["stationary"], "n": [5], "density": [0.2], "instances": 2,
    "time_limit_s": {"relative_to": "ORLA*", "multiples": [1, 4], "reference_s": 5},
}


def untimed(row):
    return {k: v for k, v in row.items() if k not in TIMING}


def rows_of(path):
    with open(path) as f:
        lines = [json.loads(line) for line in f]
    return lines[0], lines[1:]


def by_index(rows):
    return {r["index"]: untimed(r) for r in rows}


def write_spec(tmp_path, spec, name="spec.json"):
    path = tmp_path / name
    path.write_text(json.dumps(spec))
    return str(path)


def cli(*args):
    """The command's exit code, stdout and stderr; None without REARRANGE_CLI."""
    program = os.environ.get("REARRANGE_CLI")
    if not program:
        return None
    done = subprocess.run([program, *map(str, args)], capture_output=True, text=True)
    return done.returncode, done.stdout, done.stderr


def test_run_writes_the_rows_the_command_writes(tmp_path):
    spec = write_spec(tmp_path, LATTICE)
    log = tmp_path / "py.jsonl"
    seen = []
    result = rearrange.bench.run(spec, log=log, on_run=lambda row, so_far: seen.append((row, so_far)))
    assert result == {"runs_in_shard": 6, "resumed": 0, "from_reference": 0, "ran": 6, "failed": 0,
                      "interrupted": 0, "exit_code": 0}
    header, rows = rows_of(log)
    assert header["spec_path"] == spec and header["shard"] == "1/1" and header["runs_total"] == 6
    assert [r for r, _ in seen] == rows  # on_run gets each logged row, with the counts so far
    assert [s["ran"] for _, s in seen] == [1, 2, 3, 4, 5, 6]
    assert all(r["status"] == "solved" and r["valid"] for r in rows)
    # without a log: the header and the rows, as the command prints them
    streamed = rearrange.bench.run(dict(LATTICE))
    assert streamed["header"]["spec"] == header["spec"] and streamed["header"]["spec_path"] == ""
    assert by_index(streamed["rows"]) == by_index(rows)
    theirs = cli("bench", spec, "-o", tmp_path / "cli.jsonl")
    if theirs is not None:
        assert theirs[0] == 0, theirs[2]
        cli_header, cli_rows = rows_of(tmp_path / "cli.jsonl")
        assert cli_header["spec"] == header["spec"]
        assert [untimed(r) for r in cli_rows] == [untimed(r) for r in rows]
        code, out, _ = cli("bench", spec, "--size", "tiny")
        assert code == 0
        tiny = rearrange.bench.run(spec, size="tiny")
        assert [untimed(json.loads(line)) for line in out.splitlines()[1:]] == [untimed(r) for r in tiny["rows"]]


def test_a_log_cut_short_resumes_and_on_run_errors_stop_the_sweep(tmp_path):
    log = tmp_path / "log.jsonl"

    def stop_after_two(row, so_far):
        if so_far["ran"] == 2:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        rearrange.bench.run(LATTICE, log=str(log), on_run=stop_after_two)
    _, rows = rows_of(log)
    assert len(rows) == 2  # every finished run is logged
    with open(log, "a") as f:
        f.write('{"type": "run", "ind')  # a torn last line, as a killed sweep leaves
    result = rearrange.bench.run(LATTICE, log=str(log), jobs=2)
    assert (result["resumed"], result["ran"], result["exit_code"]) == (2, 4, 0)
    _, resumed = rows_of(log)
    assert by_index(resumed) == by_index(rearrange.bench.run(LATTICE)["rows"])
    again = rearrange.bench.run(LATTICE, log=str(log))
    assert (again["resumed"], again["ran"]) == (6, 0)


def test_shards_merge_into_the_whole_sweep(tmp_path):
    whole = rearrange.bench.run(LATTICE)["rows"]
    logs = []
    for i in (1, 2, 3):
        logs.append(tmp_path / f"shard{i}.jsonl")
        assert rearrange.bench.run(LATTICE, log=logs[-1], shard=(i, 3))["runs_in_shard"] == 2
    assert rearrange.bench.check(LATTICE, shard="2/3") == {"runs_total": 6, "runs_in_shard": 2}
    assert rearrange.bench.merge(logs[:1], tmp_path / "part.jsonl") == {"runs_total": 6, "rows": 2, "missing": 4}
    assert rearrange.bench.merge(logs, tmp_path / "all.jsonl") == {"runs_total": 6, "rows": 6, "missing": 0}
    header, merged = rows_of(tmp_path / "all.jsonl")
    assert header["merged_shards"] == ["1/3", "2/3", "3/3"]
    assert [untimed(r) for r in merged] == [untimed(r) for r in sorted(whole, key=lambda r: r["index"])]


def test_relative_limits_in_shards_from_a_reference_log(tmp_path):
    spec = write_spec(tmp_path, RELATIVE)
    whole = tmp_path / "whole.jsonl"
    assert rearrange.bench.run(spec, log=whole)["exit_code"] == 0
    with pytest.raises(ValueError, match=r"^shard: a spec with relative time limits .* unless --reference LOG"):
        rearrange.bench.run(spec, log=tmp_path / "s.jsonl", shard=(1, 2))
    assert not (tmp_path / "s.jsonl").exists()
    _, reference = rows_of(whole)
    logs = [tmp_path / "r1.jsonl", tmp_path / "r2.jsonl"]
    counts = [rearrange.bench.run(spec, log=log, shard=(i, 2), reference=whole) for i, log in ((1, logs[0]), (2, logs[1]))]
    assert [c["from_reference"] for c in counts] == [1, 1] and [c["ran"] for c in counts] == [2, 2]
    rearrange.bench.merge(logs, tmp_path / "merged.jsonl")
    _, merged = rows_of(tmp_path / "merged.jsonl")
    theirs = {r["index"]: r for r in reference}
    assert [r["index"] for r in merged] == sorted(theirs)
    for row in merged:
        if row["planner"] == "ORLA*":
            assert row == theirs[row["index"]]  # copied, not rerun
        else:
            assert row["time_limit_s"] == theirs[row["index"]]["time_limit_s"]
    streamed = rearrange.bench.run(spec, shard=(2, 2), reference=whole)
    assert streamed["header"]["reference"] == str(whole)
    assert [r["index"] for r in streamed["rows"]] == [r["index"] for r in rows_of(logs[1])[1]]
    cut = tmp_path / "cut.jsonl"
    cut.write_text("".join(line for line in whole.read_text().splitlines(keepends=True)
                           if '"planner":"ORLA*"' not in line or '"instance":1' not in line))
    with pytest.raises(ValueError, match=r"^reference: .*cut.jsonl: lacks 1 of the 2 runs of the reference ORLA\*"):
        rearrange.bench.run(spec, log=tmp_path / "x.jsonl", shard=(1, 2), reference=cut)
    with pytest.raises(ValueError, match="lacks 1 of the 2 runs"):
        rearrange.bench.check(spec, shard=(1, 2), reference=cut)
    assert not (tmp_path / "x.jsonl").exists()


def cli_message(tmp_path, spec_path, *flags):
    """The command's message for the spec file and flags; None without REARRANGE_CLI."""
    log = tmp_path / "cli-bad.jsonl"
    got = cli("bench", spec_path, *flags, "-o", log)
    if got is None:
        return None
    assert got[0] == 2 and not log.exists()
    return got[2].strip()


@pytest.mark.parametrize("change, kwargs, message", [
    ({"planners": [{"planner": "nope"}]}, {}, "planners[0].planner: unknown"),
    ({"instances": 0}, {}, "instances: must be"),
    ({"bogus": 1}, {}, "bogus: unknown field"),
    ({}, {"size": "huge"}, "size: the spec has no size 'huge' (sizes: tiny)"),
    ({}, {"shard": (3, 2)}, "shard: must be I/N with 1 <= I <= N, got '3/2'"),
    ({}, {"jobs": 0}, "jobs: must be in [1, 256], got 0"),
    ({}, {"reference": "absent.jsonl"}, "reference: the spec has no relative time limits"),
])
def test_bad_input_is_a_value_error_with_the_commands_message(tmp_path, change, kwargs, message):
    spec = {**LATTICE, **change}
    log = tmp_path / "log.jsonl"
    path = write_spec(tmp_path, spec)
    for given in (spec, path):
        with pytest.raises(ValueError) as e:
            rearrange.bench.run(given, log=log, **kwargs)
        assert message in str(e.value)
        assert not log.exists()
        if change:  # a dict is named "spec" where the command names the file
            assert str(e.value).startswith("spec: " if given is spec else path + ": ")
    # the command's message for the same file and flag (its parser checks --jobs itself)
    if "jobs" not in kwargs:
        flags = [x for k, v in kwargs.items() for x in (f"--{k}", "%d/%d" % v if k == "shard" else v)]
        theirs = cli_message(tmp_path, path, *flags)
        if theirs is not None:
            assert theirs.endswith(str(e.value)), theirs  # "--size: X" for "size: X"


def test_wrong_types_and_foreign_files(tmp_path):
    with pytest.raises(TypeError, match="spec: must be a path"):
        rearrange.bench.run(5)
    with pytest.raises(TypeError, match="shard: must be"):
        rearrange.bench.run(LATTICE, shard=1)
    with pytest.raises(TypeError, match="on_run: must be callable"):
        rearrange.bench.run(LATTICE, on_run=3)
    someone = tmp_path / "notes.jsonl"
    someone.write_text("my notes")
    with pytest.raises(ValueError, match="is not a bench log"):
        rearrange.bench.run(LATTICE, log=someone)
    assert someone.read_text() == "my notes"


def test_ctrl_c_stops_the_sweep_and_a_resume_reruns_the_run(tmp_path):
    # TRLB returns at once; ITRLB improves until its 30 s limit: Ctrl-C 0.5 s after TRLB's row
    # finds ITRLB running
    spec = {"name": "py-stop", "family": "tabletop", "base_seed": 3,
            "planners": [{"planner": "trlb"}, {"planner": "itrlb"}], "robots": ["stationary"],
            "n": [8], "density": [0.3], "instances": 1, "time_limit_s": [30]}
    log = tmp_path / "log.jsonl"
    seen = []
    timers = []

    def ctrl_c_soon():
        timers.append(threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)))
        timers[-1].start()

    def on_run(row, so_far):
        seen.append(row["status"])
        if row["planner"] == "trlb":
            ctrl_c_soon()

    ticks = []
    ticker = threading.Thread(target=lambda: [ticks.append(time.sleep(0.01) or time.monotonic()) for _ in range(20)])
    start = time.monotonic()
    ticker.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            rearrange.bench.run(spec, log=log, on_run=on_run)
    finally:
        [t.cancel() for t in timers]
    end = time.monotonic()
    ticker.join()
    assert end - start < 10.0
    assert len(ticks) == 20 and ticks[-1] < end  # other threads ran meanwhile: the GIL was released
    assert seen == ["solved", "interrupted"]
    assert e.value.result["interrupted"] == 1 and e.value.result["ran"] == 1
    assert e.value.result["exit_code"] == 128 + signal.SIGINT
    _, rows = rows_of(log)
    assert [r["planner"] for r in rows] == ["trlb"]  # the interrupted run is not logged
    # a resume starts it again (and is stopped the same way)
    ctrl_c_soon()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            rearrange.bench.run(spec, log=log)
    finally:
        [t.cancel() for t in timers]
    assert (e.value.result["resumed"], e.value.result["ran"], e.value.result["interrupted"]) == (1, 0, 1)
