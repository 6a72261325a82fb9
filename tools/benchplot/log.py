"""Reading `rearrange bench` logs (docs/results.md: the log) and the helpers every table shares."""
import json
import math


class BadInput(Exception):
    """Input the user can fix; the message names the file and the field. tools/plot exits 2."""


# Fields every row must have, and those of each family (the figures and tables read them).
ROW_FIELDS = ["planner", "planner_name", "n", "status", "valid", "cost", "actions", "planning_time_s",
              "time_limit_s"]
FAMILY_FIELDS = {"tabletop": ["robot", "density", "travel"],
                 "lattice": ["dimension", "buffers", "pick_swap_cost", "travel_cost", "distance"]}


def read_log(path):
    """(header, rows) of a log; a torn last line (a sweep still running) is left out."""
    try:
        with open(path) as f:
            lines = f.read().split("\n")
    except (OSError, UnicodeDecodeError) as e:
        raise BadInput(f"{path}: cannot be read ({e})")
    try:
        header = json.loads(lines[0])
    except json.JSONDecodeError:
        raise BadInput(f"{path}: line 1: not a rearrange bench log (no JSON header)")
    if not isinstance(header, dict) or header.get("type") != "header" or not isinstance(header.get("spec"), dict):
        raise BadInput(f"{path}: line 1: not a rearrange bench log header (type 'header' with a spec)")
    family = header["spec"].get("family")
    if family not in FAMILY_FIELDS:
        raise BadInput(f"{path}: line 1: spec.family: must be tabletop or lattice, got {family!r}")
    if not isinstance(header["spec"].get("name"), str):
        raise BadInput(f"{path}: line 1: spec.name: missing")
    numbered = [(i + 1, line) for i, line in enumerate(lines) if i > 0 and line.strip()]
    rows = []
    for k, (line_no, line) in enumerate(numbered):
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            if k == len(numbered) - 1:  # a torn last line
                break
            raise BadInput(f"{path}: line {line_no}: not JSON")
        if not isinstance(row, dict) or row.get("type") != "run":
            continue
        for field in ROW_FIELDS + FAMILY_FIELDS[family]:
            if field not in row:
                raise BadInput(f"{path}: line {line_no}: {field}: missing")
        rows.append(row)
    return header, rows


def log_stem(header):
    """NAME[-SIZE]: the file name of a log's figure and table."""
    return header["spec"]["name"] + (f"-{header['size']}" if header.get("size") else "")


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else float("nan")


def solved(r):
    return r["status"] == "solved" and r["valid"]


def planners_of(header):
    return [p.get("label", p["planner"]) for p in header["spec"]["planners"]]


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, int):
        return str(x)
    return f"{x:.{digits}g}" if abs(x) < 1e4 else f"{x:.0f}"


def markdown(columns, rows):
    out = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    out += ["| " + " | ".join(fmt(v) if not isinstance(v, str) else v for v in r) + " |" for r in rows]
    return "\n".join(out) + "\n"
