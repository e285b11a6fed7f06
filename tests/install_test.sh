#!/usr/bin/env bash
# Install gyrochain from BUILD_DIR into a temporary prefix, build tests/install_consumer against
# it with find_package(gyrochain), and run it and the installed CLI on the installed designs.
set -euo pipefail
build=$1
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
# The project's warning flags are its own build's, not a target the installed package exports.
if grep -rq gyrochain_warnings "$tmp/prefix"/lib*/cmake/gyrochain/; then
  echo "the installed package exports gyrochain_warnings" >&2
  exit 1
fi
cmake -S "$src/tests/install_consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/consumer" >/dev/null
design="$tmp/prefix/share/gyrochain/designs/adxrs150.json"
out=$("$tmp/consumer/consumer" "$design")
echo "$out"
[ "$out" = "sensitivity 12.5 mV/(deg/s), bandwidth 39.69 Hz" ]
# The installed CLI finds its part files from the installed designs.
"$tmp/prefix/bin/gyrochain" info "$design" | grep -q "^bandwidth   39.69 Hz"
