#!/usr/bin/env bash
# tools/plot on a spec of one's own (two densities x two time limits x two planners): one PNG
# drawing the eight groups, a Markdown row per group, and the Planner Arena export with OMPL's
# tables and one run per log row. Exit 77 (CTest SKIP) without python3-matplotlib or sqlite3.
#   bench_plot_groups_test.sh REARRANGE SOURCE_DIR
set -euo pipefail
bin="$1" src="$2"
/usr/bin/python3 -c "import matplotlib" 2>/dev/null || { echo "SKIP: python3-matplotlib is not installed"; exit 77; }
command -v sqlite3 >/dev/null || { echo "SKIP: sqlite3 is not installed"; exit 77; }
tmp="$(mktemp -d /tmp/rearrange-plot-groups-XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cat >"$tmp/sweep.json" <<'SPEC'
{"name": "density-sweep", "family": "tabletop", "base_seed": 3,
 "planners": [{"label": "TRLB", "planner": "trlb"}, {"label": "ORLA", "planner": "orla"}],
 "robots": ["stationary"], "n": [3], "density": [0.1, 0.2], "instances": 2,
 "time_limit_s": [0.1, 0.2], "runs": 1}
SPEC
"$bin" bench "$tmp/sweep.json" -o "$tmp/sweep.jsonl"
runs=$(grep -c '"type":"run"' "$tmp/sweep.jsonl")
[ "$runs" -eq 16 ] || fail "the sweep has $runs runs, expected 16"

"$src/tools/plot" "$tmp/sweep.jsonl" -o "$tmp/out" >"$tmp/stdout"
[ "$(ls "$tmp/out"/*.png | wc -l)" -eq 1 ] || fail "expected one PNG: $(ls "$tmp/out")"
png="$tmp/out/density-sweep.png" md="$tmp/out/density-sweep.md"
# the PNG's own account of what it draws: the eight groups, each once
groups=$(/usr/bin/python3 -c "from PIL import Image; print(Image.open('$png').text['Groups'])" | tr ';' '\n' | sed 's/^ //' | sort -u | wc -l)
[ "$groups" -eq 8 ] || fail "the PNG draws $groups groups, expected 8"
# a row per group (planner, density, time limit), each once, with its 2 runs
for p in TRLB ORLA; do
  for d in 0.1 0.2; do
    for t in 0.1 0.2; do
      n=$(grep -c "^| $p | $d | $t | 2 | " "$md" || true)
      [ "$n" -eq 1 ] || fail "$md has $n rows for $p, density $d, time limit $t"
    done
  done
done
[ "$(grep -c '^| \(TRLB\|ORLA\) |' "$md")" -eq 8 ] || fail "$md has other rows"
grep -q "cost \[instance units\]: median \[IQR\]" "$md" || fail "$md has no median [IQR] of the cost in instance units"

db="$tmp/arena.db"
"$src/tools/plot" "$tmp/sweep.jsonl" --planner-arena "$db" >/dev/null
for table in experiments plannerConfigs runs; do
  sqlite3 "$db" ".tables" | grep -qw "$table" || fail "$db has no table $table"
done
[ "$(sqlite3 "$db" 'SELECT count(*) FROM runs')" -eq "$runs" ] || fail "runs: not one per log row"
[ "$(sqlite3 "$db" 'SELECT count(*) FROM experiments')" -eq 4 ] || fail "experiments: expected one per density and time limit"
[ "$(sqlite3 "$db" 'SELECT count(*) FROM plannerConfigs')" -eq 2 ] || fail "plannerConfigs: expected the two planners"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs JOIN enums ON enums.name = 'status' AND enums.value = runs.status")" -eq "$runs" ] ||
  fail "runs: a status outside the enum"

# bad input: exit 2, the file named, nothing written
if "$src/tools/plot" "$tmp/missing.jsonl" --planner-arena "$tmp/bad.db" 2>"$tmp/err"; then fail "a missing log was accepted"; fi
grep -q "missing.jsonl" "$tmp/err" || fail "the message does not name the log: $(cat "$tmp/err")"
[ ! -e "$tmp/bad.db" ] || fail "a database was written for bad input"
echo '{"type": "run"}' >"$tmp/not-a-log.jsonl"
set +e
"$src/tools/plot" "$tmp/not-a-log.jsonl" -o "$tmp/bad-out" 2>"$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "exit $rc for a file that is no log, expected 2"
[ ! -e "$tmp/bad-out" ] || fail "an output folder was made for bad input"
echo PASS
