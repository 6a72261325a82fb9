"""Ctrl-C during plan(): the planner stops, its best plan so far is returned, or KeyboardInterrupt
is raised when it had none; other Python threads run meanwhile (the GIL is released)."""
import os
import signal
import threading
import time

import pytest

import rearrange

NO_FREE_SPACE = {  # two disks filling a 2 x 1 table swap places: nothing can ever move
    "type": "tabletop", "table": {"size": [2.0, 1.0]}, "robot": {"type": "stationary", "start": [1.0, 0.0]},
    "manipulation_cost": 0.001,
    "objects": [{"id": 0, "radius": 0.5, "start": [0.5, 0.5], "goal": [1.5, 0.5]},
                {"id": 1, "radius": 0.5, "start": [1.5, 0.5], "goal": [0.5, 0.5]}],
}


def ctrl_c_after(seconds):
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_returns_the_best_plan_so_far(default_scene):
    ticks = []
    ticker = threading.Thread(target=lambda: [ticks.append(time.sleep(0.01) or time.monotonic()) for _ in range(20)])
    timer = ctrl_c_after(0.5)
    start = time.monotonic()
    ticker.start()
    plan = rearrange.plan(default_scene, "itrlb", time_limit=60.0, seed=1)
    end = time.monotonic()
    elapsed = end - start
    timer.join()
    ticker.join()
    assert elapsed < 5.0
    assert plan["status"] == "solved"
    assert rearrange.validate(default_scene, plan)["valid"]
    assert len(ticks) == 20 and ticks[-1] < end  # ran beside the planner: the GIL was released


def test_ctrl_c_without_a_plan_raises_keyboard_interrupt():
    timer = ctrl_c_after(0.3)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        rearrange.plan(NO_FREE_SPACE, "mcts", time_limit=60.0)
    timer.join()
    assert time.monotonic() - start < 5.0
