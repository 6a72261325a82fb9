"""rearrange.* on tabletop instances: every function, its formats and its errors."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

import rearrange
from conftest import cli_json, load, same_report, without_times


def test_version_is_the_projects():
    assert isinstance(rearrange.__version__, str)
    assert rearrange.__version__.count(".") == 2
    cli = os.environ.get("REARRANGE_CLI")
    if cli:
        out = subprocess.run([cli, "--version"], capture_output=True, text=True, check=True).stdout
        assert rearrange.__version__ in out


def test_generate_gives_the_command_s_instance(tmp_path):
    inst = rearrange.generate(12, 0.3, robot="mobile", seed=1)
    assert inst["type"] == "tabletop"
    assert inst["robot"]["type"] == "mobile"
    assert len(inst["objects"]) == 12
    assert inst == rearrange.generate(12, 0.3, robot="mobile", seed=1)
    assert inst != rearrange.generate(12, 0.3, robot="mobile", seed=2)
    theirs = cli_json(tmp_path, "generate", "--objects", "12", "--density", "0.3", "--robot", "mobile", "--seed", "1")
    assert theirs in (None, inst)


def test_generate_options():
    inst = rearrange.generate(5, 0.2, seed=3, table=(2.0, 1.0), manipulation_cost=0.5, separation=1.0,
                              robot_start=(1.0, 0.0), name="mine")
    assert inst["table"]["size"] == [2.0, 1.0]
    assert inst["manipulation_cost"] == 0.5
    assert inst["robot"]["start"] == [1.0, 0.0]
    assert inst["name"] == "mine"


@pytest.mark.parametrize("kwargs, field", [
    (dict(objects=0, density=0.3), "objects"),
    (dict(objects=5, density=0.9), "density"),
    (dict(objects=5, density=0.3, robot="flying"), "robot"),
    (dict(objects=5, density=0.3, seed=-1), "seed"),
    (dict(objects=5, density=0.3, time_limit=0), "time_limit"),
    (dict(objects=5, density=0.3, table=(0.0, 1.0)), "table"),
    (dict(objects=5, density=0.3, separation=3.0), "separation"),
])
def test_generate_bad_input_names_the_field(kwargs, field):
    with pytest.raises(ValueError, match=r"^" + field):
        rearrange.generate(**kwargs)


def test_mobile_reach_plans_with_stands_within_reach():
    # the generator's instance with robot.reach 0.6 on a 2 x 1 table: mobile-reach plans from stands
    inst = rearrange.generate(6, 0.25, robot="mobile", seed=3, table=(2.0, 1.0))
    inst["robot"]["reach"] = 0.6
    plan = rearrange.plan(inst, "mobile-reach", iterations=30, seed=2)
    assert plan["planner"] == "mobile-reach"
    assert plan["status"] == "solved"
    assert all("pick_stand" in a and "place_stand" in a for a in plan["actions"])
    checked = rearrange.validate(inst, plan)
    assert checked["valid"], checked["reason"]
    assert checked["cost"]["total"] == pytest.approx(plan["cost"]["total"], rel=1e-12)
    assert without_times(plan) == without_times(rearrange.plan(inst, "mobile-reach", iterations=30, seed=2))
    # without reach it is STRAP: the same actions for the same seed
    del inst["robot"]["reach"]
    mine = rearrange.plan(inst, "mobile-reach", iterations=30, seed=2)
    strap = rearrange.plan(inst, "strap", iterations=30, seed=2)
    assert mine["actions"] == strap["actions"]
    with pytest.raises(ValueError, match=r"reachable_buffer_share"):
        rearrange.plan(inst, "mobile-reach", options={"reachable_buffer_share": 2.0})


def test_planners_are_listed_with_typed_options():
    listed = rearrange.planners()
    names = [p["name"] for p in listed]
    for name in ("trlb", "itrlb", "orla", "strap", "mcts"):
        assert name in names
    for p in listed:
        assert set(p) == {"name", "summary", "options"}
        for o in p["options"]:
            assert set(o) == {"name", "type", "default", "help", "paper"}
            kind = {"bool": bool, "int": int, "double": float, "string": str}[o["type"]]
            assert isinstance(o["default"], kind)
            assert o["paper"] is None or isinstance(o["paper"], kind)
    trlb = next(p for p in listed if p["name"] == "trlb")
    assert {o["name"]: o["paper"] for o in trlb["options"]}["merge_repeated"] is False


def test_every_planner_takes_the_paper_profile_and_records_it(swap4):
    for name in ("trlb", "itrlb", "orla", "strap", "mcts"):
        for profile in ("paper", "default"):
            plan = rearrange.plan(swap4, name, time_limit=10.0, seed=2, iterations=2000, options={"profile": profile})
            assert plan["status"] == "solved" and plan["stats"]["profile"] == profile
            assert rearrange.validate(swap4, plan)["valid"]
    with pytest.raises(ValueError, match=r"^options\['profile'\]: must be paper or default, got 'papers'"):
        rearrange.plan(swap4, "trlb", options={"profile": "papers"})


def test_plan_is_valid_and_deterministic(default_scene):
    plan = rearrange.plan(default_scene, "trlb", time_limit=5.0, seed=1)
    assert plan["type"] == "tabletop-plan"
    assert plan["planner"] == "trlb"
    assert plan["status"] == "solved"
    assert plan["stats"]["seed"] == 1
    v = rearrange.validate(default_scene, plan)
    assert v["valid"], v["reason"]
    assert v["cost"]["total"] == pytest.approx(plan["cost"]["total"])
    again = rearrange.plan(default_scene, "trlb", time_limit=5.0, seed=1)
    assert without_times(again) == without_times(plan)


def test_anytime_plan_with_an_iteration_budget_is_deterministic(swap4):
    a = rearrange.plan(swap4, "mcts", time_limit=30.0, seed=4, iterations=50)
    b = rearrange.plan(swap4, "mcts", time_limit=30.0, seed=4, iterations=50)
    assert without_times(a) == without_times(b)


def test_plan_matches_the_command(tmp_path, default_scene):
    theirs = cli_json(tmp_path, "plan", "{inst}", "--planner", "orla", "--seed", "3", "--iterations", "40",
                      "--option", "goal_attempt=true", inst=default_scene)
    if theirs is None:
        pytest.skip("REARRANGE_CLI not set")
    mine = rearrange.plan(default_scene, "orla", seed=3, iterations=40, options={"goal_attempt": True})
    assert without_times(mine) == without_times(theirs)


def test_plan_options_are_checked(swap4):
    with pytest.raises(ValueError, match=r"^planner: unknown planner 'nope'"):
        rearrange.plan(swap4, "nope")
    with pytest.raises(ValueError, match=r"^options\['depth'\]: unknown option for planner trlb"):
        rearrange.plan(swap4, "trlb", options={"depth": 3})
    name, option = next((p["name"], o) for p in rearrange.planners() for o in p["options"] if o["type"] == "int")
    with pytest.raises(ValueError, match=r"^options\['" + option["name"] + r"'\]: must be an integer"):
        rearrange.plan(swap4, name, options={option["name"]: "many"})
    with pytest.raises(ValueError, match=r"^options\['x'\]: must be a bool, int, float or str"):
        rearrange.plan(swap4, "trlb", options={"x": [1]})
    with pytest.raises(ValueError, match=r"^time_limit: must be positive"):
        rearrange.plan(swap4, "trlb", time_limit=-1)
    with pytest.raises(ValueError, match=r"^iterations: must be a positive integer"):
        rearrange.plan(swap4, "trlb", iterations=0)
    with pytest.raises(TypeError):
        rearrange.plan(swap4, 42)
    with pytest.raises(TypeError):
        rearrange.plan("scenes/swap4.json")


@pytest.mark.parametrize("edit, message", [
    (lambda i: i["objects"][1].update(radius=-0.1), r"^instance: objects\[1\]\.radius: must be positive"),
    (lambda i: i.pop("table"), r"^instance: .*table"),
    (lambda i: i.update(colour="red"), r"^instance: .*colour"),
    (lambda i: i["objects"][0].update(start=[0.3, float("nan")]), r"^instance: objects\[0\]\.start"),
    (lambda i: i["objects"][0].update(start=[0.3, object()]), r"^instance: objects\[0\]\.start\[1\]: must be a dict"),
    (lambda i: i["objects"][0].update(id=2 ** 70), r"^instance: objects\[0\]\.id: is too large"),
    (lambda i: i["objects"][2].update(start=[0.7, 0.5]), r"^instance: .*overlap"),
])
def test_bad_instances_name_the_field(swap4, edit, message):
    edit(swap4)
    for call in (lambda: rearrange.plan(swap4), lambda: rearrange.validate(swap4, {"type": "tabletop-plan",
                                                                                   "actions": []})):
        with pytest.raises(ValueError, match=message):
            call()


def test_numpy_values_are_taken(swap4):
    swap4["objects"][0]["start"] = np.array([0.3, 0.5])
    swap4["objects"][0]["id"] = np.int64(0)
    assert rearrange.validate(swap4, {"type": "tabletop-plan", "actions": []})["valid"] is False


def test_validate_reports_like_the_command(swap4, swap4_plan):
    v = rearrange.validate(swap4, swap4_plan)
    assert v["valid"] is True and v["reason"] == "" and v["actions"] == len(swap4_plan["actions"])
    assert set(v["cost"]) == {"travel", "manipulation", "total"}
    bad = dict(swap4_plan, actions=swap4_plan["actions"][1:])
    v = rearrange.validate(swap4, bad)
    assert v["valid"] is False and v["cost"] is None
    assert v["violation"] and v["reason"] and "action_index" in v
    with pytest.raises(ValueError, match=r"^plan: actions\[0\]\.object"):
        rearrange.validate(swap4, {"type": "tabletop-plan", "actions": [{"pick": [0, 0], "place": [0, 0]}]})


def test_a_python_function_as_planner(swap4, swap4_plan):
    calls = []

    def scripted(instance, time_limit, seed):
        calls.append((instance["name"], time_limit, seed))
        return {"type": "tabletop-plan", "actions": swap4_plan["actions"]}

    plan = rearrange.plan(swap4, scripted, time_limit=3.0, seed=7)
    assert calls == [(swap4["name"], 3.0, 7)]
    assert plan["planner"] == "scripted" and plan["status"] == "solved" and plan["stats"]["seed"] == 7
    assert plan["cost"] == rearrange.validate(swap4, swap4_plan)["cost"]


def test_a_python_planner_s_invalid_plan_is_refused(swap4, swap4_plan):
    def lazy(instance, time_limit, seed):
        return {"type": "tabletop-plan", "actions": swap4_plan["actions"][:1]}

    def liar(instance, time_limit, seed):
        return {"type": "tabletop-plan", "actions": swap4_plan["actions"],
                "cost": {"travel": 0.0, "manipulation": 0.0, "total": 0.0}}

    def garbage(instance, time_limit, seed):
        return {"type": "tabletop-plan", "actions": "all of them"}

    def failing(instance, time_limit, seed):
        raise ZeroDivisionError("my bug")

    reason = rearrange.validate(swap4, lazy(None, 0, 0))["reason"]
    with pytest.raises(ValueError, match=r"^planner lazy: the plan is invalid: ") as e:
        rearrange.plan(swap4, lazy)
    assert str(e.value).endswith(reason)
    with pytest.raises(ValueError, match=r"^planner liar: cost mismatch"):
        rearrange.plan(swap4, liar)
    with pytest.raises(ValueError, match=r"^planner garbage: its plan: actions"):
        rearrange.plan(swap4, garbage)
    with pytest.raises(ZeroDivisionError, match="my bug"):
        rearrange.plan(swap4, failing)
    with pytest.raises(ValueError, match=r"^options: "):
        rearrange.plan(swap4, lazy, options={"a": 1})


def test_a_python_planner_may_say_it_has_no_plan(swap4):
    def gave_up(instance, time_limit, seed):
        return {"type": "tabletop-plan", "status": "timed_out", "actions": []}

    plan = rearrange.plan(swap4, gave_up)
    assert plan["status"] == "timed_out" and plan["actions"] == []


def test_simulate_swap4_succeeds_like_the_command(tmp_path, swap4, swap4_plan):
    report = rearrange.simulate(swap4, swap4_plan)
    assert report["success"] is True, report["failures"]
    assert report["tolerance_mm"] == 5.0
    assert "image_check" not in report
    same_report(report, cli_json(tmp_path, "simulate", "{i}", "{p}", i=swap4, p=swap4_plan))


def test_simulate_scales_an_instance_with_reach_unless_world_scale_is_given(tmp_path):
    # scenes/mobile-reach.json has robot.reach 0.6: the world scale is 0.30 m / 0.6; no actions, so fast
    inst = load("mobile-reach.json")
    plan = {"type": "tabletop-plan", "actions": []}
    report = rearrange.simulate(inst, plan)
    assert report["world_scale"] == pytest.approx(0.30 / 0.6)
    assert report["base_travel_ratio"] is None and report["model_corners"] == 0
    same_report(report, cli_json(tmp_path, "simulate", "{i}", "{p}", i=inst, p=plan))
    assert rearrange.simulate(inst, plan, world_scale=0.4)["world_scale"] == 0.4
    given = cli_json(tmp_path, "simulate", "{i}", "{p}", "--world-scale", "0.4", i=inst, p=plan)
    assert given is None or given["world_scale"] == 0.4


def test_simulate_with_the_kinematic_robot_like_the_command(tmp_path, swap4, swap4_plan):
    report = rearrange.simulate(swap4, swap4_plan, robot_dynamics="kinematic")
    assert report["success"] is True, report["failures"]
    assert report["robot_dynamics"] == "kinematic"
    assert "robot_dynamics" not in rearrange.simulate(swap4, swap4_plan, robot_dynamics="multibody")
    same_report(report, cli_json(tmp_path, "simulate", "{i}", "{p}", "--robot-dynamics", "kinematic",
                                 i=swap4, p=swap4_plan))


def test_simulate_with_evidence(tmp_path, swap4, swap4_plan):
    report = rearrange.simulate(swap4, swap4_plan, tolerance_mm=5.0, render_dir=str(tmp_path / "ev"),
                                width=160, height=120, fps=1, view="top")
    assert report["success"] is True
    assert report["image_check"]["success"] is True
    names = {pathlib.Path(p).name for p in report["evidence"]}
    assert {"start.png", "goal.png", "final.png", "animation.gif", "summary.png", "replay.html", "index.html"} <= names
    assert all(pathlib.Path(p).is_file() for p in report["evidence"])
    bare = rearrange.simulate(swap4, swap4_plan, render_dir=str(tmp_path / "bare"), width=160, fps=1, view="top",
                              replay=False, speedup=4.0)
    assert "replay.html" not in {pathlib.Path(p).name for p in bare["evidence"]}
    assert not (tmp_path / "bare" / "replay.html").exists()


def test_simulate_bad_options_name_the_keyword(tmp_path, swap4, swap4_plan):
    cases = [
        (dict(tolerance_mm=0), r"^tolerance_mm: must be positive"),
        (dict(world_scale=1000), r"^world_scale: must be in"),
        (dict(disk_height=-1), r"^disk_height: must be in"),
        (dict(robot_dynamics="rigid"), r"^robot_dynamics: must be multibody or kinematic, got 'rigid'"),
        (dict(render_dir=str(tmp_path / "e"), fps=100), r"^fps: must be in"),
        (dict(render_dir=str(tmp_path / "e"), speedup=0), r"^speedup: must be in"),
        (dict(render_dir=str(tmp_path / "e"), width=5), r"^width/height: must be between 16"),
        (dict(render_dir=str(tmp_path / "e"), width=8000, height=8000), r"^width/height: .*beyond the limit"),
        (dict(render_dir=str(tmp_path / "e"), view="side"), r"^view: must be perspective or top"),
        (dict(render_dir=str(tmp_path / "e"), elevation=95), r"^elevation: must be in"),
        (dict(render_dir=str(tmp_path / "e"), id_resolution=20), r"^id_resolution: must be in"),
        (dict(width=320), r"^width: applies to rendered evidence"),
        (dict(replay=False), r"^replay: applies to rendered evidence"),
        (dict(speedup=2), r"^speedup: applies to rendered evidence"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match=message):
            rearrange.simulate(swap4, swap4_plan, **kwargs)
    assert not (tmp_path / "e").exists()
    with pytest.raises(TypeError, match="unexpected keyword argument 'colour'"):
        rearrange.simulate(swap4, swap4_plan, colour="red")


def test_render_gives_an_rgb_array(swap4, swap4_plan):
    top = rearrange.render(swap4)
    assert top.shape == (480, 640, 3) and top.dtype == np.uint8
    assert top.std() > 0
    with_plan = rearrange.render(swap4, swap4_plan, view="top", width=200, height=100)
    assert with_plan.shape == (100, 200, 3)
    side = rearrange.render(swap4, swap4_plan, view="perspective", width=96, height=64, azimuth=30)
    assert side.shape == (64, 96, 3) and side.dtype == np.uint8
    with pytest.warns(UserWarning, match="the plan is invalid"):
        rearrange.render(swap4, dict(swap4_plan, actions=swap4_plan["actions"][:1]), width=32, height=32)


def test_render_takes_the_gl_back_end(swap4, swap4_plan):
    egl = rearrange.render(swap4, swap4_plan, width=96, height=64, gl="egl")
    osmesa = rearrange.render(swap4, swap4_plan, width=96, height=64, gl="osmesa")
    assert egl.shape == osmesa.shape == (64, 96, 3)
    assert np.abs(egl.astype(int) - osmesa.astype(int)).mean() <= 1.0
    with pytest.raises(ValueError, match=r"^gl: must be egl, osmesa or auto, got 'vulkan'"):
        rearrange.render(swap4, gl="vulkan")


def test_render_sizes_are_limited(swap4):
    with pytest.raises(ValueError, match=r"^width: must be between 16 and 8192"):
        rearrange.render(swap4, width=8193)
    with pytest.raises(ValueError, match=r"^height: must be between 16"):
        rearrange.render(swap4, height=2)
    with pytest.raises(ValueError, match=r"^width/height: an image of 8000 x 8000 pixels is beyond the limit"):
        rearrange.render(swap4, width=8000, height=8000)
    with pytest.raises(ValueError, match=r"^view: must be top or perspective"):
        rearrange.render(swap4, view="side")


def test_closed_loop_simulate_and_rollout(swap4, swap4_plan):
    perturb = {"grasp_offset_mm": 3}
    report = rearrange.simulate(swap4, swap4_plan, closed_loop=True, observe="physics", perturb=perturb, seed=2)
    assert report["closed_loop"]["observe"] == "physics"
    assert report["success"]
    assert all("place_adjustments" in o for o in report["objects"])
    again = rearrange.simulate(swap4, swap4_plan, closed_loop=True, observe="physics", perturb=perturb, seed=2)
    again.pop("wall_time_s"), report.pop("wall_time_s")
    assert again == report
    out = rearrange.rollout(swap4, swap4_plan, episodes=2, seed=3, jobs=2, closed_loop=True, observe="physics",
                            perturb=perturb)
    assert out["summary"]["episodes"] == 2 and len(out["episodes"]) == 2
    assert out["summary"]["corrections"]["total"] >= 0
    assert [e["episode"] for e in out["episodes"]] == [0, 1]
    with pytest.raises(ValueError, match="observe: needs closed_loop=True"):
        rearrange.simulate(swap4, swap4_plan, observe="physics")
    with pytest.raises(ValueError, match="perturb.grasp_offset_mm"):
        rearrange.simulate(swap4, swap4_plan, perturb={"grasp_offset_mm": -1})
    drop = [{"kind": "drop", "action": 1}]
    dropped = rearrange.simulate(swap4, swap4_plan, closed_loop=True, observe="physics", faults=drop)
    assert dropped["faults"] == drop
    assert dropped["failures"][0]["kind"] == "object_dropped" and dropped["failures"][0]["recovered"]
    assert dropped["success"] and len(dropped["replans"]) == 1
    with pytest.raises(ValueError, match=r"faults\[0\]\.kind"):
        rearrange.simulate(swap4, swap4_plan, faults=[{"kind": "shove", "action": 0}])


def _with_reach(instance, reach):
    robot = dict(instance["robot"], type="mobile")
    if reach is not None:
        robot["reach"] = reach
    return dict(instance, robot=robot)


def test_optimize_stands_never_raises_the_cost_and_is_valid(swap4, swap4_plan):
    for reach in (None, 0.3, 0.5):
        inst = _with_reach(swap4, reach)
        before = rearrange.validate(inst, swap4_plan)
        assert before["valid"], before["reason"]
        plan = rearrange.optimize_stands(inst, swap4_plan)
        assert all("pick_stand" in a and "place_stand" in a for a in plan["actions"])
        after = rearrange.validate(inst, plan)
        assert after["valid"], after["reason"]
        assert after["cost"]["total"] == pytest.approx(plan["cost"]["total"])
        assert after["cost"]["total"] <= before["cost"]["total"]
    # without reach one stand, where the base starts, serves every action
    plan = rearrange.optimize_stands(_with_reach(swap4, None), swap4_plan)
    start = swap4["robot"]["start"]
    assert {tuple(a[k]) for a in plan["actions"] for k in ("pick_stand", "place_stand")} == {(start[0], 0.0)}
    assert plan["cost"]["travel"] == 0.0


def test_optimize_stands_bad_input(swap4, swap4_plan):
    with pytest.raises(ValueError, match=r"^instance: robot\.type"):
        rearrange.optimize_stands(dict(swap4, robot=dict(swap4["robot"], type="stationary")), swap4_plan)
    with pytest.raises(ValueError, match=r"^plan: action 0: pick .* is farther than robot\.reach"):
        rearrange.optimize_stands(_with_reach(swap4, 0.1), swap4_plan)
    with pytest.raises(ValueError, match=r"robot\.reach: must be positive"):
        rearrange.optimize_stands(_with_reach(swap4, -1.0), swap4_plan)
