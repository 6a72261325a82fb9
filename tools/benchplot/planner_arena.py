"""Logs -> an OMPL benchmark database (the schema of ompl_benchmark_statistics.py, which Planner
Arena reads): an experiment per log and combination of the axes besides the planner, a
plannerConfigs row per planner label and options, one `runs` row per log row, and each run's
improvement trace in `progress`."""
import json
import os
import sqlite3
import tempfile

from benchplot.groups import AXES, value_text
from benchplot.log import log_stem, solved

SCHEMA = """
CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL,
    timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024),
    cpuinfo TEXT, date DATETIME, seed INTEGER, setup TEXT,
    family VARCHAR(16), robot VARCHAR(16), n INTEGER, density REAL, dimension INTEGER, buffers INTEGER,
    pick_swap_cost REAL, travel_cost REAL, iterations INTEGER);
CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);
CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
    time REAL, solved BOOLEAN, correct_solution BOOLEAN, status ENUM, best_cost REAL,
    solution_length REAL, actions INTEGER, time_to_first_solution REAL, time_to_best_solution REAL,
    iterations INTEGER, lower_bound REAL, memory REAL, instance INTEGER, run INTEGER,
    seed VARCHAR(24), key VARCHAR(256), verdict TEXT,
    FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
    FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
CREATE TABLE progress (runid INTEGER, time REAL, best_cost REAL, PRIMARY KEY (runid, time),
    FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
"""

# The `status` enum: the log's statuses (docs/results.md), in this order.
STATUSES = ["solved", "timed_out", "infeasible", "invalid_input", "crashed", "killed", "error"]

PROPERTIES = ["robot", "n", "density", "dimension", "buffers", "pick_swap_cost", "travel_cost", "iterations"]


def sqlite_integer(v):
    """SQLite integers are signed 64-bit: a larger value (a seed) is kept as text."""
    return v if v is None or -2 ** 63 <= v < 2 ** 63 else str(v)


def experiment_key(family, row):
    return tuple((row["pick_swap_cost"], row["travel_cost"]) if a == "costs" else row.get(a)
                 for a, _ in AXES[family] if a != "planner")


def export(logs, path):
    """Writes the database of logs [(header, rows)] at path (replacing it), or nothing."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".planner-arena-", suffix=".db")
    os.close(fd)
    try:
        db = sqlite3.connect(tmp)
        db.executescript(SCHEMA)
        statuses = list(STATUSES)
        for header, rows in logs:
            for r in rows:
                if r["status"] not in statuses:
                    statuses.append(r["status"])
        db.executemany("INSERT INTO enums VALUES ('status', ?, ?)", list(enumerate(statuses)))
        planners = {}
        for header, rows in logs:
            add_log(db, header, rows, planners, statuses)
        db.commit()
        db.close()
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def add_log(db, header, rows, planners, statuses):
    family = header["spec"]["family"]
    experiments = {}
    for r in rows:
        experiments.setdefault(experiment_key(family, r), []).append(r)
    axes = [a for a, _ in AXES[family] if a != "planner"]
    varying = [i for i, a in enumerate(axes) if len({k[i] for k in experiments}) > 1]
    for key, rs in experiments.items():
        name = " ".join([log_stem(header)] + [f"{axes[i]}={value_text(axes[i], key[i])}" for i in varying])
        props = {a: rs[0].get(a) for a in PROPERTIES}
        labels = {r["planner"] for r in rs}
        cur = db.execute(
            "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname, cpuinfo,"
            " date, seed, setup, family, " + ", ".join(PROPERTIES) + ") VALUES (" + ", ".join("?" * (12 + len(PROPERTIES))) + ")",
            [name, sum(r["planning_time_s"] or 0 for r in rs), rs[0]["time_limit_s"], 0, len(rs) // max(1, len(labels)),
             f"rearrange {header.get('version', '?')} ({header.get('git_commit', '?')[:10]})", header.get("host"),
             header.get("cpu"), header.get("started"), sqlite_integer(header.get("base_seed")),
             json.dumps(header["spec"], sort_keys=True), family] + [props[a] for a in PROPERTIES])
        experiment_id = cur.lastrowid
        for r in rs:
            add_run(db, experiment_id, planner_id(db, planners, r), r, family, statuses)


def planner_id(db, planners, row):
    settings = json.dumps({"planner": row["planner_name"], "options": row.get("options") or {}}, sort_keys=True)
    key = (row["planner"], settings)
    if key not in planners:
        planners[key] = db.execute("INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)", key).lastrowid
    return planners[key]


def add_run(db, experiment_id, planner, r, family, statuses):
    cur = db.execute(
        "INSERT INTO runs (experimentid, plannerid, time, solved, correct_solution, status, best_cost,"
        " solution_length, actions, time_to_first_solution, time_to_best_solution, iterations, lower_bound,"
        " memory, instance, run, seed, key, verdict) VALUES (" + ", ".join("?" * 19) + ")",
        [experiment_id, planner, r["planning_time_s"], int(solved(r)), int(bool(r["valid"])),
         statuses.index(r["status"]), r["cost"], r["travel"] if family == "tabletop" else r["distance"],
         r["actions"], r.get("time_to_first_s"), r.get("time_to_best_s"), r.get("iterations_done"),
         r.get("lower_bound"), r.get("peak_rss_mib"), r.get("instance"), r.get("run"),
         None if r.get("seed") is None else str(r["seed"]), r.get("key"), r.get("verdict")])
    # the best cost at each time of the trace (one sample per time, as the table's key wants)
    best = {}
    for t, c in zip(r.get("trace_s") or [], r.get("trace_cost") or []):
        best[t] = min(c, best.get(t, c))
    db.executemany("INSERT INTO progress VALUES (?, ?, ?)", [(cur.lastrowid, t, c) for t, c in sorted(best.items())])
