"""The rows of a log grouped by every axis that varies in it, and each group's statistics:
success rate, and medians with their interquartile range in the instance's own units."""
import json

import numpy

from benchplot.log import fmt, markdown, solved

# (axis, heading) in the order of the tables' columns; "costs" is (pick_swap_cost, travel_cost).
AXES = {
    "tabletop": [("planner", "planner"), ("robot", "robot"), ("n", "n"), ("density", "density"),
                 ("reach", "reach"), ("time_limit_s", "time limit [s]"),
                 ("time_multiple", "x reference's time"), ("iterations", "iterations")],
    "lattice": [("planner", "planner"), ("dimension", "dim"), ("n", "m"), ("buffers", "k"),
                ("costs", "c_p:c_t"), ("time_limit_s", "time limit [s]"), ("iterations", "iterations")],
}

# (field, heading, over): the measures of a group; over "solved" runs or "all" of them.
MEASURES = {
    "tabletop": [("cost", "cost [instance units]", "solved"), ("actions", "actions", "solved"),
                 ("travel", "travel [instance units]", "solved"), ("planning_time_s", "time [s]", "all")],
    "lattice": [("cost", "cost (c_p N + c_t D)", "solved"), ("actions", "operations N", "solved"),
                ("distance", "distance [cells]", "solved"), ("planning_time_s", "time [s]", "all")],
}


def options_text(options):
    return " ".join(f"{k}={v}" for k, v in sorted(options.items())) if options else ""


def axis_value(row, axis, planner_options):
    if axis == "costs":
        return (row["pick_swap_cost"], row["travel_cost"])
    if axis == "planner":
        # a label run with several option sets is as many planners
        opts = options_text(row.get("options") or {})
        return row["planner"] + (f" ({opts})" if len(planner_options[row["planner"]]) > 1 else "")
    return row.get(axis)


def value_text(axis, v):
    if axis == "costs":
        return f"{v[0]:g}:{v[1]:g}"
    if axis == "dimension":
        return f"{v}D"
    return "-" if v is None else (v if isinstance(v, str) else fmt(v))


class Grouping:
    """The axes that vary in `rows` (in AXES order) and the rows of each combination of their
    values, groups in the order they first appear in the log (the spec's order)."""

    def __init__(self, family, rows):
        self.family = family
        planner_options = {}
        for r in rows:
            planner_options.setdefault(r["planner"], set()).add(json.dumps(r.get("options") or {}, sort_keys=True))
        values = {a: [] for a, _ in AXES[family]}
        for r in rows:
            for a in values:
                v = axis_value(r, a, planner_options)
                if v not in values[a]:
                    values[a].append(v)
        # the planner always; every other axis where it varies. Relative limits (time_multiple)
        # differ from cell to cell: the multiple is the axis, not the seconds it came to
        relative = any(r.get("time_multiple") is not None for r in rows)
        self.axes = [a for a, _ in AXES[family]
                     if a == "planner" or (len(values[a]) > 1 and not (relative and a == "time_limit_s"))]
        self.values = {a: values[a] for a in self.axes}
        self.groups = {}
        for r in rows:
            self.groups.setdefault(tuple(axis_value(r, a, planner_options) for a in self.axes), []).append(r)

    def heading(self, axis):
        return dict(AXES[self.family])[axis]

    def label(self, key, axes=None):
        """'density 0.2, time limit [s] 0.1' for the values of `axes` (default: all) in key."""
        axes = self.axes if axes is None else axes
        return ", ".join(f"{self.heading(a)} {value_text(a, key[self.axes.index(a)])}" for a in axes)


def quartiles(xs):
    """(median, first quartile, third quartile), NaNs without values."""
    xs = [x for x in xs if x is not None]
    if not xs:
        return (float("nan"),) * 3
    q1, med, q3 = numpy.percentile(xs, [25, 50, 75])
    return float(med), float(q1), float(q3)


def group_stats(family, rows):
    """{"runs", "success", field: (median, q1, q3) for each measure, "peak_rss_mib": median}."""
    ok = [r for r in rows if solved(r)]
    stats = {"runs": len(rows), "success": len(ok) / len(rows) if rows else float("nan"),
             "peak_rss_mib": quartiles(r.get("peak_rss_mib") for r in rows)[0]}
    for field, _, over in MEASURES[family]:
        stats[field] = quartiles(r.get(field) for r in (ok if over == "solved" else rows))
    return stats


def spread_text(q):
    med, q1, q3 = q
    return "-" if med != med else f"{fmt(med)} [{fmt(q1)}, {fmt(q3)}]"


def groups_table(grouping):
    """A Markdown row per group: its axes, runs, success and median [IQR] of each measure."""
    family = grouping.family
    columns = [grouping.heading(a) for a in grouping.axes] + ["runs", "success"] + \
        [f"{h}: median [IQR]" for _, h, _ in MEASURES[family]] + ["peak MiB"]
    out = []
    for key, rs in grouping.groups.items():
        s = group_stats(family, rs)
        out.append([value_text(a, v) for a, v in zip(grouping.axes, key)] + [s["runs"], s["success"]] +
                   [spread_text(s[f]) for f, _, _ in MEASURES[family]] + [s["peak_rss_mib"]])
    return markdown(columns, out)
