#!/usr/bin/env bash
# Render report.html in headless Chromium: every figure must be present with a nonzero size,
# and the page must render to a PNG screenshot.
# usage: browser_test.sh GYROCHAIN_BINARY
set -euo pipefail
cli=$1
src=$(cd "$(dirname "$0")/.." && pwd)
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || { echo "FAIL: chromium is not installed (scripts/bootstrap installs it)"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$cli" report "$src/designs/adxrs150.json" --trials 2000 --quiet --out "$tmp/report" >/dev/null
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --user-data-dir="$tmp/profile" --virtual-time-budget=5000)
timeout 120 "$browser" "${flags[@]}" --dump-dom "file://$tmp/report/report.html" >"$tmp/dom.html" 2>/dev/null
figures=$(grep -o 'data-figures="[0-9]*"' "$tmp/dom.html" | grep -o '[0-9]*' || true)
rendered=$(grep -o 'data-figures-rendered="[0-9]*"' "$tmp/dom.html" | grep -o '[0-9]*' || true)
echo "figures: ${figures:-none}, rendered with nonzero size: ${rendered:-none}"
[ -n "$figures" ] && [ "$figures" -ge 7 ] || { echo "FAIL: expected at least 7 figures"; exit 1; }
[ "$rendered" = "$figures" ] || { echo "FAIL: not every figure rendered"; exit 1; }
timeout 120 "$browser" "${flags[@]}" --window-size=1100,3000 --screenshot="$tmp/report.png" \
  "file://$tmp/report/report.html" >/dev/null 2>&1
size=$(stat -c %s "$tmp/report.png" 2>/dev/null || echo 0)
echo "screenshot: $size bytes"
[ "$size" -gt 10000 ] || { echo "FAIL: screenshot missing or empty"; exit 1; }
if [ -n "${GYROCHAIN_KEEP_SCREENSHOT:-}" ]; then cp "$tmp/report.png" "$GYROCHAIN_KEEP_SCREENSHOT"; fi
