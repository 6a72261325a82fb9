#!/usr/bin/env bash
# Build check: no binary that links OSMesa may also link libGL/GLX/OpenGL (glvnd would take
# the gl* calls and every frame would be black).
set -euo pipefail
bin="$1"
checked=0
for f in "$bin"/*; do
  [ -x "$f" ] && [ -f "$f" ] || continue
  libs=$(ldd "$f" 2>/dev/null || true)
  echo "$libs" | grep -q "libOSMesa" || continue
  checked=$((checked + 1))
  if echo "$libs" | grep -E -q "libGL\.so|libGLX|libOpenGL\.so"; then
    echo "FAIL: $f links OSMesa and libGL:"; echo "$libs" | grep -E "OSMesa|libGL|GLX|OpenGL"; exit 1
  fi
done
[ "$checked" -gt 0 ] || { echo "FAIL: no binary in $bin links OSMesa"; exit 1; }
echo "ok: $checked binaries link OSMesa and none links libGL"
