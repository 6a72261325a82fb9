"""rearrange.lattice.*: the lattice family with the tabletop's conventions."""
import pathlib

import pytest

import rearrange.lattice as lattice
from conftest import cli_json, same_report, without_times


def test_generate_is_seeded_and_like_the_command(tmp_path):
    inst = lattice.generate((2, 3), buffers=2, pick_swap_cost=2.0, travel_cost=0.5, seed=5)
    assert inst["type"] == "lattice" and inst["shape"] == [2, 3] and inst["buffers"] == 2
    assert sorted(inst["start"]) == list(range(1, 7)) and inst["goal"] == list(range(1, 7))
    assert inst == lattice.generate([2, 3], buffers=2, pick_swap_cost=2.0, travel_cost=0.5, seed=5)
    theirs = cli_json(tmp_path, "lattice", "generate", "--shape", "2x3", "--buffers", "2", "--pick-swap-cost", "2",
                      "--travel-cost", "0.5", "--seed", "5")
    assert theirs in (None, inst)


@pytest.mark.parametrize("kwargs, message", [
    (dict(shape=(0, 3)), r"^shape\[0\]: must be at least 1"),
    (dict(shape=(2, 3), buffers=0), r"^buffers: must be at least 1"),
    (dict(shape=(2, 3), pick_swap_cost=-1.0), r"^pick_swap_cost: must be non-negative"),
    (dict(shape=(2, 3), seed=2 ** 64), r"^seed: is out of range"),
])
def test_generate_bad_input(kwargs, message):
    with pytest.raises(ValueError, match=message):
        lattice.generate(**kwargs)


def test_planners_are_the_lattice_family_s():
    names = [p["name"] for p in lattice.planners()]
    assert {"single", "sweep", "dp", "opt", "mcts"} <= set(names)
    assert "trlb" not in names


def test_paper_profile_passes_through(fig3):
    for name in ("single", "sweep", "dp", "opt", "mcts"):
        plan = lattice.plan(fig3, name, time_limit=10.0, seed=2, options={"profile": "paper"})
        assert plan["status"] == "solved" and plan["stats"]["profile"] == "paper"
        assert lattice.validate(fig3, plan)["valid"]
    mcts = lattice.plan(fig3, "mcts", time_limit=10.0, seed=2, options={"profile": "paper", "step_iterations": 20})
    assert mcts["stats"]["counters"]["committed_steps"] == mcts["cost"]["operations"]
    with pytest.raises(ValueError, match=r"^options\['profile'\]: must be paper or default"):
        lattice.plan(fig3, "dp", options={"profile": "fast"})


def test_plan_validate_and_determinism(fig3):
    for name in ("single", "dp", "opt"):
        plan = lattice.plan(fig3, name, time_limit=5.0, seed=2)
        assert plan["type"] == "lattice-plan" and plan["status"] == "solved" and plan["planner"] == name
        v = lattice.validate(fig3, plan)
        assert v["valid"], v["reason"]
        assert v["operations"] == len(plan["operations"])
        assert v["cost"]["total"] == pytest.approx(plan["cost"]["total"])
    a = lattice.plan(fig3, "mcts", seed=9, iterations=30)
    b = lattice.plan(fig3, "mcts", seed=9, iterations=30)
    assert without_times(a) == without_times(b)
    assert lattice.plan(fig3)["planner"] == "dp"


def test_validate_invalid_plan_and_bad_input(fig3, fig3_plan):
    v = lattice.validate(fig3, dict(fig3_plan, operations=fig3_plan["operations"][:-1]))
    assert v["valid"] is False and v["cost"] is None and v["violation"] and "operation_index" in v
    with pytest.raises(ValueError, match=r"^instance: start"):
        lattice.validate(dict(fig3, start=[1, 1, 2, 3, 4, 5, 6, 7]), fig3_plan)
    with pytest.raises(ValueError, match=r"^plan: operations\[0\]\.cell"):
        lattice.validate(fig3, {"type": "lattice-plan", "operations": [{"cell": "one", "pick": 1, "place": None}]})
    with pytest.raises(ValueError, match=r"^planner: unknown planner 'trlb'"):
        lattice.plan(fig3, "trlb")


def test_a_python_function_as_lattice_planner(fig3, fig3_plan):
    plan = lattice.plan(fig3, lambda inst, limit, seed: fig3_plan, seed=3)
    assert plan["status"] == "solved" and plan["stats"]["seed"] == 3
    assert plan["operations"] == fig3_plan["operations"]

    def broken(inst, limit, seed):
        return dict(fig3_plan, operations=fig3_plan["operations"][1:])

    with pytest.raises(ValueError, match=r"^planner broken: the plan is invalid: "):
        lattice.plan(fig3, broken)


def test_simulate_like_the_command(tmp_path, fig3, fig3_plan):
    report = lattice.simulate(fig3, fig3_plan)
    assert report["type"] == "lattice-sim-report"
    assert report["success"] is True, report["failures"]
    assert report["correct_cells"] == 8
    same_report(report, cli_json(tmp_path, "lattice", "simulate", "{i}", "{p}", i=fig3, p=fig3_plan))


def test_simulate_with_the_kinematic_robot_like_the_command(tmp_path, fig3, fig3_plan):
    report = lattice.simulate(fig3, fig3_plan, robot_dynamics="kinematic")
    assert report["success"] is True, report["failures"]
    assert report["robot_dynamics"] == "kinematic"
    same_report(report, cli_json(tmp_path, "lattice", "simulate", "{i}", "{p}", "--robot-dynamics", "kinematic",
                                 i=fig3, p=fig3_plan))
    with pytest.raises(ValueError, match=r"^robot_dynamics: must be multibody or kinematic"):
        lattice.simulate(fig3, fig3_plan, robot_dynamics="fast")


def test_simulate_options_and_evidence(tmp_path, fig3, fig3_plan):
    report = lattice.simulate(fig3, fig3_plan, render_dir=str(tmp_path / "ev"), width=96, height=64, fps=1,
                              id_resolution=1)
    assert report["image_check"]["success"] is True
    assert {"start.png", "final.png"} <= {pathlib.Path(p).name for p in report["evidence"]}
    with pytest.raises(ValueError, match=r"^cell_size: must be in \(0, 0.2\] m"):
        lattice.simulate(fig3, fig3_plan, cell_size=0.5)
    with pytest.raises(ValueError, match=r"^time_limit: must be positive"):
        lattice.simulate(fig3, fig3_plan, time_limit=0)
    with pytest.raises(TimeoutError, match=r"time_limit"):
        lattice.simulate(fig3, fig3_plan, time_limit=1e-3)
    with pytest.raises(TypeError, match="unexpected keyword argument 'world_scale'"):
        lattice.simulate(fig3, fig3_plan, world_scale=1.0)


def test_render_draws_the_start_cells_and_the_plan(fig3, fig3_plan):
    import numpy as np
    still = lattice.render(fig3)
    assert still.shape == (480, 640, 3) and still.dtype == np.uint8 and still.std() > 0
    # swapping the objects of cells 1 and 2 swaps what is seen there: the tray (1 x 8 cells,
    # margins of 4% of its length) fills the width, centred in the height
    swapped = lattice.render(dict(fig3, start=[3, 2] + fig3["start"][2:]))
    px_per_cell = 640 / 8.64
    col = [int((0.32 + k + 0.5) * px_per_cell) for k in (0, 1)]

    def close(a, b):
        return np.abs(a.astype(int) - b.astype(int)).max() <= 6

    assert close(still[240, col[0]], swapped[240, col[1]]) and close(still[240, col[1]], swapped[240, col[0]])
    assert not close(still[240, col[0]], still[240, col[1]])
    diagram = lattice.render(fig3, fig3_plan)
    assert diagram.shape == still.shape and (diagram != still).any()
    side = lattice.render(fig3, fig3_plan, view="perspective", width=96, height=64, azimuth=30)
    assert side.shape == (64, 96, 3)
    annotated = lattice.render(fig3, fig3_plan, plain=False)
    assert annotated.shape[1] > 640
    with pytest.warns(UserWarning, match="the plan is invalid"):
        lattice.render(fig3, dict(fig3_plan, operations=fig3_plan["operations"][:-1]), width=64, height=32)


def test_render_bad_input(fig3):
    with pytest.raises(ValueError, match=r"^view: must be top or perspective"):
        lattice.render(fig3, view="side")
    with pytest.raises(ValueError, match=r"^width: must be between 16 and 8192"):
        lattice.render(fig3, width=8193)
    with pytest.raises(ValueError, match=r"^instance: a 1 x 2000 lattice leaves"):
        lattice.render(lattice.generate((1, 2000), seed=1))
    with pytest.raises(TypeError, match="unexpected keyword argument 'colour'"):
        lattice.render(fig3, colour="red")
