#!/usr/bin/env python3
"""Generate an instance, plan it with TRLB, re-check the plan with the validator, execute it in
Bullet and save the pictures: the plan diagram, a three-quarter view, and the simulation's own
evidence (start, goal, after every place, final, animation) with its verdict from pixels.

    PYTHONPATH=build/python python3 examples/python/generate_plan_simulate.py OUT_DIR

Writes into OUT_DIR: instance.json, plan.json, report.json, plan.png, perspective.png and
evidence/. Exit 0 when the plan is valid and its execution succeeded, 1 otherwise.
"""
import json
import pathlib
import sys
import zlib
import struct

import rearrange


def write_png(path, image):
    """A (height, width, 3) uint8 array as an RGB PNG, with the standard library alone."""
    height, width, _ = image.shape
    raw = b"".join(b"\x00" + image[y].tobytes() for y in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 6)) +
                     chunk(b"IEND", b""))


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = pathlib.Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    print(f"rearrange {rearrange.__version__}")

    instance = rearrange.generate(objects=8, density=0.3, robot="stationary", seed=1)
    plan = rearrange.plan(instance, planner="trlb", time_limit=5.0, seed=1)
    check = rearrange.validate(instance, plan)
    print(f"plan: {plan['status']}, {len(plan['actions'])} actions, cost {plan['cost']['total']:.4f}; "
          f"validator: {'valid' if check['valid'] else 'INVALID: ' + check['reason']}")

    report = rearrange.simulate(instance, plan, tolerance_mm=5.0, render_dir=str(out / "evidence"),
                                width=320, height=240, fps=2)
    image_check = report["image_check"]
    print(f"simulation: {'success' if report['success'] else 'FAILED'}, max goal error "
          f"{report['max_goal_error_mm']:.2f} mm; from pixels: "
          f"{'success' if image_check['success'] else 'FAILED'}, {len(report['evidence'])} evidence files")

    write_png(out / "plan.png", rearrange.render(instance, plan, view="top", width=640, height=640))
    write_png(out / "perspective.png", rearrange.render(instance, plan, view="perspective", width=640, height=480))
    for name, value in (("instance", instance), ("plan", plan), ("report", report)):
        (out / f"{name}.json").write_text(json.dumps(value, indent=2) + "\n")
    print(f"written to {out}/")
    return 0 if check["valid"] and report["success"] else 1


if __name__ == "__main__":
    sys.exit(main())
