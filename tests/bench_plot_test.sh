#!/usr/bin/env bash
# tools/plot on smoke logs of both families: a PNG and a Markdown table per log, the table's
# rows matching the log. Exit 77 (CTest SKIP) without Debian's python3-matplotlib.
#   bench_plot_test.sh REARRANGE SOURCE_DIR
set -euo pipefail
bin="$1" src="$2"
/usr/bin/python3 -c "import matplotlib" 2>/dev/null || { echo "SKIP: python3-matplotlib is not installed"; exit 77; }
tmp="$(mktemp -d /tmp/rearrange-plot-XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
for s in strap-fig6 lattice-fig9; do
  "$bin" bench "$src/scenes/experiments/$s.json" --size smoke -o "$tmp/$s.jsonl"
done
"$src/tools/plot" "$tmp/strap-fig6.jsonl" "$tmp/lattice-fig9.jsonl" -o "$tmp/out" >"$tmp/stdout"
for s in strap-fig6 lattice-fig9; do
  png="$tmp/out/$s-smoke.png" md="$tmp/out/$s-smoke.md"
  [ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "FAIL: $png is no PNG"; exit 1; }
  grep -q "^| " "$md" || { echo "FAIL: $md has no table"; exit 1; }
done
# lattice-fig9 smoke: 1 instance x 2 buffer counts x 2 cost ratios x 3 planners (single, the
# paper profile's MCTS-MBLR and the improved one) = 12 cells of 1 run
rows=$(grep -c "^| 1D | 6 |" "$tmp/out/lattice-fig9-smoke.md")
[ "$rows" -eq 12 ] || { echo "FAIL: lattice-fig9 table has $rows rows, expected 12"; exit 1; }
# strap-fig6 smoke: a ratio row per robot and non-reference planner (the sampled ORLA*, 3 paper, 3 improved)
rows=$(grep -c "^| \(stationary\|mobile\) | 4 |" "$tmp/out/strap-fig6-smoke.md")
[ "$rows" -eq 14 ] || { echo "FAIL: strap-fig6 table has $rows rows, expected 14"; exit 1; }
echo PASS
