"""The papers' eight figures and their tables: strap-fig5..8 (Hu et al. 2025, Figs. 5-8) and
lattice-fig6..9 (Gao and Yu, Figs. 6-9), in the papers' layouts and units."""
import collections
import math

from benchplot.log import markdown, mean, planners_of, solved

TABLE_UNITS = 1000.0  # the papers' table is 1000 units wide; ours is 1 m


# --- tabletop (STRAP paper) -------------------------------------------------------------------


def tabletop_cells(rows):
    cells = collections.defaultdict(list)
    for r in rows:
        cells[(r["robot"], r["n"], r["planner"])].append(r)
    return cells


def tabletop_table(header, rows):
    cells = tabletop_cells(rows)
    out = []
    for robot in header["spec"]["robots"]:
        for n in header["spec"]["n"]:
            for p in planners_of(header):
                rs = cells.get((robot, n, p), [])
                if not rs:
                    continue
                ok = [r for r in rs if solved(r)]
                out.append([robot, n, p, len(rs), len(ok) / len(rs), mean(r["actions"] for r in ok),
                            mean(r["travel"] * TABLE_UNITS for r in ok), mean(r["cost"] * TABLE_UNITS for r in ok),
                            mean(r["planning_time_s"] for r in rs), mean(r.get("peak_rss_mib") for r in rs)])
    return markdown(["robot", "n", "planner", "runs", "success", "actions", "travel [units]",
                     "cost [units]", "time [s]", "peak MiB"], out)


def grouped_bars(ax, header, cells, robot, value, log=False):
    labels = planners_of(header)
    ns = header["spec"]["n"]
    width = 0.8 / len(labels)
    for i, p in enumerate(labels):
        ys = [value(cells.get((robot, n, p), [])) for n in ns]
        ax.bar([j + (i - (len(labels) - 1) / 2) * width for j in range(len(ns))], ys, width, label=p)
    ax.set_xticks(range(len(ns)), [str(n) for n in ns])
    if log:
        ax.set_yscale("log")


def success(rs):
    return len([r for r in rs if solved(r)]) / len(rs) if rs else float("nan")


def plot_strap_fig5(header, rows, ax_grid):
    cells = tabletop_cells(rows)
    metrics = [("success rate", success, False),
               ("actions", lambda rs: mean(r["actions"] for r in rs if solved(r)), False),
               ("travel cost [units]", lambda rs: mean(r["travel"] * TABLE_UNITS for r in rs if solved(r)), False),
               ("time [s]", lambda rs: mean(r["planning_time_s"] for r in rs), True)]
    for i, robot in enumerate(header["spec"]["robots"]):
        for j, (name, fn, log) in enumerate(metrics):
            ax = ax_grid[i][j]
            grouped_bars(ax, header, cells, robot, fn, log)
            ax.set_title(f"{robot}: {name}", fontsize=9)
            ax.set_xlabel("objects n", fontsize=8)


def best_at(r, t):
    best = None
    for s, c in zip(r.get("trace_s", []), r.get("trace_cost", [])):
        if s <= t:
            best = c if best is None else min(best, c)
    return best


# Time as a multiple of ORLA*'s mean time. The paper's ORLA* takes seconds, ours milliseconds,
# so the axis goes well past 1 (log scale) to show the anytime planners catching up.
FRACTIONS = [0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100]


def fig6_fractions(header):
    limits = header["spec"]["time_limit_s"]
    return limits["multiples"] if isinstance(limits, dict) else FRACTIONS


def fig6_curves(header, rows):
    """(robot, n) -> {planner: [mean cost ratio to ORLA* at each fraction of ORLA*'s mean time]}.
    A log of reruns (time_limit_s.relative_to: a run per multiple, as the paper has it) gives
    each point from its own runs; an older log of one run per planner reads its trace."""
    limits = header["spec"]["time_limit_s"]
    reruns = isinstance(limits, dict)
    labels = planners_of(header)
    ref = limits["relative_to"] if reruns else labels[0]  # ORLA*
    cells = tabletop_cells(rows)
    curves = {}
    for robot in header["spec"]["robots"]:
        for n in header["spec"]["n"]:
            # the mean over every reference run, as the sweep set the limits from it
            t_ref = mean(r["planning_time_s"] for r in cells.get((robot, n, ref), []))
            refs = {r["instance"]: r for r in cells.get((robot, n, ref), []) if solved(r)}
            if not refs:
                continue
            curve = {}
            for p in labels:
                if p == ref:
                    continue
                ys = []
                runs = [r for r in cells.get((robot, n, p), []) if r["instance"] in refs]
                for f in fig6_fractions(header):
                    if reruns:
                        at = [r for r in runs if r.get("time_multiple") == f]
                        best = [r["cost"] if solved(r) else None for r in at]
                    else:
                        at = runs
                        best = [best_at(r, f * t_ref) for r in runs]
                    # a point only once every task has a plan, so the mean is over the same tasks
                    ys.append(float("nan") if None in best or not best else
                              mean(b / refs[r["instance"]]["cost"] for b, r in zip(best, at)))
                curve[p] = ys
            curves[(robot, n)] = (t_ref, curve)
    return curves


def plot_strap_fig6(header, rows, ax_grid):
    curves = fig6_curves(header, rows)
    for i, robot in enumerate(header["spec"]["robots"]):
        for j, n in enumerate(header["spec"]["n"]):
            ax = ax_grid[i][j]
            if (robot, n) not in curves:
                continue
            t_ref, curve = curves[(robot, n)]
            for p, ys in curve.items():
                ax.plot(fig6_fractions(header), ys, marker="o", ms=3, label=p)
            ax.axhline(1.0, color="grey", lw=0.8, ls="--")
            ax.set_title(f"{robot}, n={n} (ORLA* mean {t_ref:.2g} s)", fontsize=9)
            ax.set_xscale("log")
            ax.set_xlabel("time / ORLA*'s mean time", fontsize=8)
            ax.set_ylabel("cost / ORLA*'s", fontsize=8)


def fig6_table(header, rows):
    out = []
    fractions = fig6_fractions(header)
    shown = [f for f in (0.5, 1, 10, 100) if f in fractions] or fractions[:4]
    for (robot, n), (t_ref, curve) in fig6_curves(header, rows).items():
        for p, ys in curve.items():
            out.append([robot, n, p, t_ref] + [ys[fractions.index(f)] for f in shown])
    return markdown(["robot", "n", "planner", "ORLA* mean time [s]"] +
                    [f"cost / ORLA*'s at {f:g} x its time" for f in shown], out)


def line_vs_n(ax, header, cells, robot, fn):
    ns = header["spec"]["n"]
    for p in planners_of(header):
        ax.plot(ns, [fn(cells.get((robot, n, p), [])) for n in ns], marker="o", label=p)
    ax.set_xticks(ns)
    ax.set_xlabel("objects n", fontsize=8)


def plot_strap_fig7(header, rows, ax_grid):
    cells = tabletop_cells(rows)
    for j, robot in enumerate(header["spec"]["robots"]):
        ax = ax_grid[0][j]
        line_vs_n(ax, header, cells, robot, success)
        ax.set_ylim(-0.05, 1.05)
        ax.set_title(f"{robot}: success rate", fontsize=9)


def plot_strap_fig8(header, rows, ax_grid):
    cells = tabletop_cells(rows)
    for j, robot in enumerate(header["spec"]["robots"]):
        line_vs_n(ax_grid[0][j], header, cells, robot, success)
        ax_grid[0][j].set_ylim(-0.05, 1.05)
        ax_grid[0][j].set_title(f"{robot}: success rate", fontsize=9)
        grouped_bars(ax_grid[1][j], header, cells, robot,
                     lambda rs: mean(r["cost"] * TABLE_UNITS for r in rs if solved(r)))
        ax_grid[1][j].set_title(f"{robot}: total cost [units]", fontsize=9)


# --- lattice (Gao and Yu) ---------------------------------------------------------------------


def lattice_ratio_key(r):
    return (r["dimension"], r["n"], r["instance"], r["pick_swap_cost"], r["travel_cost"])


def lattice_cells(rows):
    """(dim, n, k, costs, planner) -> rows, each with ratio = distance (or cost) / single's."""
    single = {}
    for r in rows:
        if r["planner_name"] == "single" and solved(r):
            single.setdefault(lattice_ratio_key(r), r)
    cells = collections.defaultdict(list)
    for r in rows:
        s = single.get(lattice_ratio_key(r))
        r = dict(r)
        if solved(r) and s:
            r["distance_ratio"] = r["distance"] / s["distance"] if s["distance"] > 0 else 1.0
            r["cost_ratio"] = r["cost"] / s["cost"] if s["cost"] > 0 else 1.0
        cells[(r["dimension"], r["n"], r["buffers"], (r["pick_swap_cost"], r["travel_cost"]), r["planner"])].append(r)
    return cells


def lattice_table(header, rows):
    cells = lattice_cells(rows)
    out = []
    for (dim, n, k, costs, p), rs in sorted(cells.items(), key=lambda kv: kv[0][:4] + (str(kv[0][4]),)):
        ok = [r for r in rs if solved(r)]
        out.append([f"{dim}D", n, k, f"{costs[0]:g}:{costs[1]:g}", p, len(rs), len(ok) / len(rs),
                    mean(r["actions"] for r in ok), mean(r["distance"] for r in ok),
                    mean(r.get("distance_ratio") for r in ok), mean(r.get("cost_ratio") for r in ok),
                    mean(r["planning_time_s"] for r in rs)])
    return markdown(["dim", "m", "k", "c_p:c_t", "planner", "runs", "success", "N", "distance",
                     "distance / single", "cost / single", "time [s]"], out)


def lattice_lines(ax, header, cells, value, planners, costs=None, log=False):
    spec = header["spec"]
    for p in planners:
        for k in spec["buffers"]:
            for c in ([tuple(costs)] if costs else [tuple(c) for c in spec["costs"]]):
                for dim in spec["dimensions"]:
                    ys = [mean(value(r) for r in cells.get((dim, n, k, c, p), [])) for n in spec["n"]]
                    if all(math.isnan(y) for y in ys):
                        continue
                    label = f"{p}, {k} buffers" if len(planners) > 1 else f"{k} buffers"
                    ax.plot(spec["n"], ys, marker="o", ms=4, label=label)
    ax.set_xlabel("objects m", fontsize=8)
    if log:
        ax.set_yscale("log")


def plot_lattice_time_ratio(header, rows, ax_grid, planners, ratio_label):
    cells = lattice_cells(rows)
    lattice_lines(ax_grid[0][0], header, cells, lambda r: r["planning_time_s"], planners, log=True)
    ax_grid[0][0].set_title("computation time [s]", fontsize=9)
    lattice_lines(ax_grid[0][1], header, cells, lambda r: r.get("distance_ratio"), planners)
    ax_grid[0][1].set_title(ratio_label, fontsize=9)


def plot_lattice_fig6(header, rows, ax_grid):
    labels = [p for p in planners_of(header) if p != "single"]
    plot_lattice_time_ratio(header, rows, ax_grid, labels, "distance / single-buffer optimum")


def plot_lattice_fig7(header, rows, ax_grid):
    labels = [p for p in planners_of(header) if p != "single"]
    plot_lattice_time_ratio(header, rows, ax_grid, labels, "distance / single-buffer optimum (1D)")


def plot_lattice_fig8(header, rows, ax_grid):
    labels = [p for p in planners_of(header) if p != "single"]
    plot_lattice_time_ratio(header, rows, ax_grid, labels, "distance / single-buffer plan (2D)")


def plot_lattice_fig9(header, rows, ax_grid):
    cells = lattice_cells(rows)
    labels = [p for p in planners_of(header) if p != "single"]
    for j, c in enumerate(header["spec"]["costs"][:2]):
        ax = ax_grid[0][j]
        lattice_lines(ax, header, cells, lambda r: r.get("cost_ratio"), labels, costs=c)
        ax.set_title(f"cost / single-buffer optimum, c_p:c_t = {c[0]:g}:{c[1]:g}", fontsize=8)
        ax.axhline(1.0, color="grey", lw=0.8, ls="--")


FIGURES = {
    # name: (rows, cols, plot, table, paper caption)
    "strap-fig5": (2, 4, plot_strap_fig5, tabletop_table, "STRAP paper Fig. 5"),
    "strap-fig6": (2, 3, plot_strap_fig6, fig6_table, "STRAP paper Fig. 6"),
    "strap-fig7": (1, 2, plot_strap_fig7, tabletop_table, "STRAP paper Fig. 7"),
    "strap-fig8": (2, 2, plot_strap_fig8, tabletop_table, "STRAP paper Fig. 8"),
    "lattice-fig6": (1, 2, plot_lattice_fig6, lattice_table, "lattice paper Fig. 6"),
    "lattice-fig7": (1, 2, plot_lattice_fig7, lattice_table, "lattice paper Fig. 7"),
    "lattice-fig8": (1, 2, plot_lattice_fig8, lattice_table, "lattice paper Fig. 8"),
    "lattice-fig9": (1, 2, plot_lattice_fig9, lattice_table, "lattice paper Fig. 9"),
}


def write_paper_figure(name, header, rows, stem, path):
    """The figure of paper spec `name` as a PNG at path."""
    import matplotlib.pyplot as plt

    nrows, ncols, plot, _, caption = FIGURES[name]
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.2 * ncols, 2.7 * nrows), squeeze=False)
    plot(header, rows, axes)
    # one legend for the figure, below the panels
    handles, labels = next((ax.get_legend_handles_labels() for ax in axes.flat if ax.get_legend_handles_labels()[0]),
                           ([], []))
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 5), fontsize=8, frameon=False)
    fig.suptitle(f"{caption} ({stem}, {len(rows)} runs, commit {header['git_commit'][:10]})", fontsize=10)
    fig.tight_layout(rect=(0, 0.04 + 0.04 * math.ceil(len(labels) / 5) / nrows, 1, 1))
    fig.savefig(path, dpi=80)
    plt.close(fig)
