"""Experiments (docs/python.md, "Experiments"): an experiment spec run as `rearrange bench` runs it.

run(spec, log=None, size=None, shard=(1, 1), jobs=1, on_run=None, reference=None) runs the spec
(a path or a dict) into the resumable JSON Lines log `log` (without it, the result holds the
header and the rows) and returns the counts; check(spec, size=None, shard=(1, 1), reference=None)
is `rearrange bench --check`; merge(logs, out) is `rearrange bench merge`.

    import rearrange
    result = rearrange.bench.run("scenes/experiments/strap-fig5.json", log="fig5.jsonl", size="smoke")
    result["exit_code"]                                  # 0: every run finished with a valid plan
"""
from ._rearrange import bench as _bench

run = _bench.run
check = _bench.check
merge = _bench.merge

__all__ = ["run", "check", "merge"]
