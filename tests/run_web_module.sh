#!/usr/bin/env bash
# CTest's web.module: the page's module in Node (tests/web/module_test.mjs), or skipped (exit 77,
# CTest's SKIP_RETURN_CODE) with the reason when Node or build-web/gyrochain.js is missing, so the
# test is always registered and a fresh clone's suite says what it did not run.
# usage: run_web_module.sh NODE   (NODE: the node binary CMake found, or empty)
set -u
node=${1:-}
cd "$(dirname "$0")/.."
if [ -z "$node" ] || ! [ -x "$node" ]; then
  echo "web.module: skipped: node is not installed"
  exit 77
fi
if ! [ -f build-web/gyrochain.js ]; then
  echo "web.module: skipped: build-web/gyrochain.js is not built (run scripts/web)"
  exit 77
fi
exec "$node" tests/web/module_test.mjs
