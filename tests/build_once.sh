#!/usr/bin/env bash
# The second README command right after the first builds nothing: configuring the built
# tree again (as scripts/setup.sh does) leaves every object and executable up to date.
# Usage: build_once.sh SOURCE_DIR BUILD_DIR. Exits 77 (skipped) when the tree was not up
# to date to begin with (sources edited since the last build).
set -euo pipefail
source_dir=$1 build_dir=$2
steps_to_do() { cmake --build "$build_dir" -- -n | grep -E '/(c\+\+|g\+\+|gcc|cc) |cmake_link_script' || true; }
if [ -n "$(steps_to_do)" ]; then
  echo "the build tree is not up to date (sources changed since it was built): build it first"
  exit 77
fi
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
stale=$(steps_to_do)
if [ -n "$stale" ]; then
  echo "a second configure left $(echo "$stale" | wc -l) compile or link steps to do, e.g.:"
  echo "$stale" | head -3 | cut -c1-300
  exit 1
fi
echo "a second configure left nothing to build"
