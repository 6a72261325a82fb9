#!/usr/bin/env python3
"""An external lattice planner in Python, run by `rearrange bench` beside the built-in ones.

Protocol (docs/results.md, "External planners"): the instance JSON arrives on standard input;
REARRANGE_TIME_LIMIT, REARRANGE_SEED and REARRANGE_FAMILY (and REARRANGE_ITERATIONS with an
iteration budget) are in the environment; one plan in the published format goes to standard
output. Use it from a spec as
    {"label": "py-cycles", "command": ["python3", "cycle_following.py"]}
(commands start in the spec's folder). This one follows each cycle of the permutation with
a single buffer: lift the first misplaced object, then at each cell swap the held object in
for the one that is there, until the cycle closes.
"""
import json
import sys


def plan(instance):
    start, goal = instance["start"], instance["goal"]
    cells = len(start)
    where = {obj: cell for cell, obj in enumerate(start, 1)}    # object -> its cell now
    home = {obj: cell for cell, obj in enumerate(goal, 1)}      # object -> its goal cell
    content = {cell: obj for cell, obj in enumerate(start, 1)}  # cell -> object now
    ops = []
    for first in range(1, cells + 1):
        if content[first] == goal[first - 1]:
            continue
        held = content[first]
        ops.append({"cell": first, "pick": held, "place": None})
        content[first] = None
        while True:
            target = home[held]
            picked = content[target]  # None when the cycle closes at `first`
            ops.append({"cell": target, "pick": picked, "place": held})
            content[target] = held
            if picked is None:
                break
            held = picked
    return {"type": "lattice-plan", "planner": "py-cycles", "status": "solved", "operations": ops}


def main():
    instance = json.load(sys.stdin)
    if instance.get("type") != "lattice":
        print("cycle_following.py: only lattice instances", file=sys.stderr)
        return 2
    json.dump(plan(instance), sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
