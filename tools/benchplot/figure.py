"""The figure of any log: a row of panels per combination of the axes that vary besides the
planner and the x axis (objects n where it varies), one series per planner. Success rates as
bars; cost, actions, travel and planning time as medians with interquartile bars."""
import matplotlib.pyplot as plt

from benchplot.groups import MEASURES, group_stats, value_text

MAX_FACETS = 16  # rows of panels; the table holds every group


def layout(grouping):
    """(x axis or None, facet axes, facet keys in order)."""
    others = [a for a in grouping.axes if a != "planner"]
    x = "n" if "n" in others else (others[0] if others else None)
    facet_axes = [a for a in others if a != x]
    facets = []
    for key in grouping.groups:
        f = tuple(key[grouping.axes.index(a)] for a in facet_axes)
        if f not in facets:
            facets.append(f)
    return x, facet_axes, facets


def write_groups_figure(grouping, title, path):
    """Draws the figure at path (its PNG text "Groups" lists the groups drawn, "Description"
    the rows of panels); returns the rows' labels."""
    x, facet_axes, facets = layout(grouping)
    shown = facets[:MAX_FACETS]
    planners = grouping.values["planner"]
    xs = grouping.values[x] if x else [None]
    columns = [("success rate", None)] + [(h, f) for f, h, _ in MEASURES[grouping.family]]
    fig, axes = plt.subplots(len(shown), len(columns), figsize=(3.0 * len(columns), 2.5 * len(shown) + 0.9),
                             squeeze=False)
    width = 0.8 / len(planners)
    labels = []
    for i, facet in enumerate(shown):
        facet_text = ", ".join(f"{grouping.heading(a)} {value_text(a, v)}" for a, v in zip(facet_axes, facet))
        labels.append(facet_text or "all runs")
        for p_i, planner in enumerate(planners):
            offset = (p_i - (len(planners) - 1) / 2) * width
            stats = [group_stats(grouping.family, grouping.groups.get(group_key(grouping, planner, x, xv,
                                                                                facet_axes, facet), []))
                     for xv in xs]
            positions = [j + offset for j in range(len(xs))]
            for c, (heading, field) in enumerate(columns):
                ax = axes[i][c]
                if field is None:
                    ax.bar(positions, [s["success"] if s["runs"] else 0 for s in stats], width, label=planner)
                    ax.set_ylim(0, 1.05)
                else:
                    med = [s[field][0] if s["runs"] else float("nan") for s in stats]
                    low = [m - s[field][1] if s["runs"] else 0 for m, s in zip(med, stats)]
                    high = [s[field][2] - m if s["runs"] else 0 for m, s in zip(med, stats)]
                    ax.errorbar(positions, med, yerr=[low, high], marker="o", ms=4, capsize=3, label=planner)
                    if field == "planning_time_s":
                        ax.set_yscale("log")
                ax.set_title(f"{heading}" + (f"\n{facet_text}" if facet_text else ""), fontsize=8)
                ax.set_xticks(range(len(xs)), [value_text(x, v) if x else "" for v in xs], fontsize=7)
                ax.tick_params(axis="y", labelsize=7)
                if x:
                    ax.set_xlabel(grouping.heading(x), fontsize=8)
    handles, names = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, names, loc="lower center", ncol=min(len(names), 5), fontsize=8, frameon=False)
    note = f"; the first {MAX_FACETS} of {len(facets)} rows" if len(facets) > MAX_FACETS else ""
    fig.suptitle(f"{title}: medians with interquartile bars{note}", fontsize=10)
    fig.tight_layout(rect=(0, 0.5 / (2.5 * len(shown) + 0.9), 1, 1))
    # what is drawn, for readers of the file (and its test)
    drawn = [grouping.label(k) for k in grouping.groups
             if tuple(k[grouping.axes.index(a)] for a in facet_axes) in shown]
    fig.savefig(path, dpi=80, metadata={"Description": "rows: " + "; ".join(labels), "Groups": "; ".join(drawn)})
    plt.close(fig)
    return labels


def group_key(grouping, planner, x, x_value, facet_axes, facet):
    values = {"planner": planner, **dict(zip(facet_axes, facet))}
    if x:
        values[x] = x_value
    return tuple(values[a] for a in grouping.axes)
