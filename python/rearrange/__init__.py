"""rearrange: tabletop and lattice rearrangement planning, an independent validator, physics
execution in Bullet and rendering (docs/python.md).

Instances, plans and reports are plain dicts shaped exactly like the published JSON formats
(docs/formats.md); bad input raises ValueError with the message the command-line program prints.

    import rearrange
    inst = rearrange.generate(12, 0.3, seed=1)
    plan = rearrange.plan(inst, "trlb", time_limit=2.0, seed=1)
    rearrange.validate(inst, plan)["valid"]              # True
    report = rearrange.simulate(inst, plan, render_dir="evidence")
    image = rearrange.render(inst, plan)                 # (480, 640, 3) uint8

rearrange.lattice has generate, planners, plan, validate and simulate for lattice instances;
rearrange.bench runs experiment specs (run, check, merge) as `rearrange bench` does.
"""
import os as _os

from . import _layout, _rearrange

# The robot models of this tree (build/share/rearrange, or PREFIX/share/rearrange when installed),
# found from the package's own folder so that an installed prefix may be moved;
# $REARRANGE_DATA_DIR overrides it.
_rearrange._set_data_directory(
    _os.path.normpath(_os.path.join(_os.path.dirname(_os.path.abspath(__file__)), _layout.DATA_RELATIVE)))

from ._rearrange import (__version__, generate, planners, plan, validate, optimize_stands,  # noqa: E402
                         simulate, rollout, render, _time_plan_cpp)
from . import lattice, bench  # noqa: E402

__all__ = ["__version__", "generate", "planners", "plan", "validate", "optimize_stands", "simulate", "rollout",
           "render", "lattice", "bench"]
