"""The lattice family (docs/python.md): pick-n-swaps with k buffers on a rows x cols lattice.

generate(shape, buffers=1, pick_swap_cost=1.0, travel_cost=1.0, seed=0), planners(),
plan(instance, planner="dp", ...), validate(instance, plan), simulate(instance, plan, ...) and
render(instance, plan=None, view="top", ...), with the conventions of the tabletop functions in
rearrange.
"""
from ._rearrange import lattice as _lattice

generate = _lattice.generate
planners = _lattice.planners
plan = _lattice.plan
validate = _lattice.validate
simulate = _lattice.simulate
render = _lattice.render
_time_plan_cpp = _lattice._time_plan_cpp

__all__ = ["generate", "planners", "plan", "validate", "simulate", "render"]
