#!/usr/bin/env bash
# Install the build into a temporary prefix, move the prefix, and use it from there: no path of
# the source or build tree inside it, `rearrange simulate --render` works, and a program of one's
# own configured from an empty folder finds the package, links and runs (issue 13).
# With the Python module built, the moved package is imported from the prefix's Python path and
# plans and simulates (its data found from the package's own folder).
# Usage: install_test.sh BUILD_DIR SOURCE_DIR [PYTHON PYTHON_DIR]  (PYTHON_DIR relative to the prefix)
set -euo pipefail
build="$1"
src="$2"
python="${3:-}"
python_dir="${4:-}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

cmake --install "$build" --prefix "$tmp/first" >/dev/null
mv "$tmp/first" "$tmp/moved"
prefix="$tmp/moved"

for p in "$src" "$build" "$tmp/first"; do
  if grep -rlF "$p" "$prefix" >/dev/null 2>&1; then
    echo "install_test: the installed tree names $p:" >&2
    grep -rlF "$p" "$prefix" >&2
    exit 1
  fi
done
for f in bin/rearrange lib/cmake/rearrange/rearrangeConfig.cmake share/rearrange/robots/kr5/kr5_sixx_r650.urdf \
         include/rearrange/tabletop/planner.h include/rearrange/sim/executor.h share/doc/rearrange/LICENSE; do
  [ -e "$prefix/$f" ] || { echo "install_test: $f is not installed" >&2; exit 1; }
done

# the moved program finds its data beside itself
"$prefix/bin/rearrange" --version
"$prefix/bin/rearrange" simulate "$src/scenes/swap4.json" "$src/scenes/swap4.plan.json" \
  -o "$tmp/report.json" --render "$tmp/evidence" --width 320 --height 240 --fps 2
[ -s "$tmp/evidence/final.png" ] || { echo "install_test: no final.png" >&2; exit 1; }

# a program of one's own, configured outside the source tree against the moved prefix
cmake -S "$src/examples/installed_package" -B "$tmp/mine" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/mine" -j2 >/dev/null
"$tmp/mine/plan_and_execute"
# REARRANGE_DATA_DIR overrides the package's folder, and a wrong one is said clearly
if REARRANGE_DATA_DIR="$tmp/nowhere" "$tmp/mine/plan_and_execute" 2>"$tmp/err"; then
  echo "install_test: a wrong REARRANGE_DATA_DIR was accepted" >&2
  exit 1
fi
grep -q "REARRANGE_DATA_DIR=$tmp/nowhere holds no robots/ folder" "$tmp/err"

# a planner of one's own: registered, benchmarked beside TRLB by the library's runner, simulated
cmake -S "$src/examples/custom_planner" -B "$tmp/custom" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/custom" -j2 >/dev/null
(cd "$tmp" && "$tmp/custom/compare_with_trlb" "$src/examples/custom_planner/sweep.json" greedy.jsonl) | tee "$tmp/custom.out"
grep -q '"planner_name":"greedy-buffer"' "$tmp/greedy.jsonl"
grep -q '"planner_name":"trlb"' "$tmp/greedy.jsonl"
grep -q "executed: success" "$tmp/custom.out"
# the same command resumes the finished sweep: nothing runs again
(cd "$tmp" && "$tmp/custom/compare_with_trlb" "$src/examples/custom_planner/sweep.json" greedy.jsonl) | grep -q "12 resumed, 0 run now"

# the Python module, moved with the prefix: imported from there (not from the build tree), it
# finds the models beside itself
if [ -n "$python" ]; then
  [ -f "$prefix/$python_dir/rearrange/__init__.py" ] || { echo "install_test: no $python_dir/rearrange" >&2; exit 1; }
  (cd "$tmp" && env -u REARRANGE_DATA_DIR PYTHONPATH="$prefix/$python_dir" PYTHONDONTWRITEBYTECODE=1 \
     "$python" - "$prefix" "$src/scenes/swap4.json" "$src/scenes/swap4.plan.json" <<'PY'
import json, os, sys
import rearrange
prefix, inst_path, plan_path = sys.argv[1:]
assert os.path.realpath(rearrange.__file__).startswith(os.path.realpath(prefix)), rearrange.__file__
assert os.path.realpath(rearrange._rearrange._data_directory()).startswith(os.path.realpath(prefix))
inst = json.load(open(inst_path))
plan = rearrange.plan(inst, "trlb", time_limit=5.0, seed=1)
assert rearrange.validate(inst, plan)["valid"]
report = rearrange.simulate(inst, json.load(open(plan_path)))
assert report["success"], report["failures"]
print("install_test: the moved Python module plans and simulates,", rearrange.__version__)
PY
  )
fi
echo "install_test: passed"
