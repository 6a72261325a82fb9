#!/usr/bin/env python3
"""What a Python rearrange.plan() call costs beyond the C++ call it makes: TRLB on the default
scene (scenes/default.json, as tools/demo plans it), timed from Python (dict in, validated
plan dict out, GIL released, Ctrl-C watched) and in C++ (planner created by name and solved, in
a loop inside the module: rearrange._time_plan_cpp). Rounds alternate so that both see the same
machine; the figures are medians and minima over all calls.

    PYTHONPATH=build/python python3 bench/python_overhead.py [CALLS]

Target (issue 13): the Python call within 1 ms of the C++ call.
"""
import json
import pathlib
import statistics
import sys
import time

import rearrange

SCENE = pathlib.Path(__file__).resolve().parents[1] / "scenes" / "default.json"


def main():
    calls = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    instance = json.loads(SCENE.read_text())
    args = dict(planner="trlb", time_limit=10.0, seed=1)
    plan = rearrange.plan(instance, **args)  # warm up both paths
    rearrange._time_plan_cpp(instance, 5, **args)
    assert plan["status"] == "solved"

    python, cpp = [], []
    rounds, per_round = 10, max(1, calls // 10)
    for _ in range(rounds):
        for _ in range(per_round):
            start = time.perf_counter()
            rearrange.plan(instance, **args)
            python.append(time.perf_counter() - start)
        cpp += rearrange._time_plan_cpp(instance, per_round, **args)

    def ms(xs):
        return f"median {statistics.median(xs) * 1e3:8.3f} ms   min {min(xs) * 1e3:8.3f} ms"

    overhead = statistics.median(python) - statistics.median(cpp)
    print(f"trlb on {SCENE.name} ({len(instance['objects'])} objects), {len(python)} calls each")
    print(f"  Python rearrange.plan   {ms(python)}")
    print(f"  C++ create + solve      {ms(cpp)}")
    print(f"  overhead (medians)      {overhead * 1e3:8.3f} ms   (min to min {(min(python) - min(cpp)) * 1e3:.3f} ms;"
          f" target: within 1 ms)")


if __name__ == "__main__":
    main()
