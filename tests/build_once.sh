#!/usr/bin/env bash
# The second README command right after the first builds nothing: configuring the built
# tree again (as scripts/setup.sh does) leaves every object and executable up to date.
# Usage: build_once.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$1 build_dir=$2
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
stale=$(cmake --build "$build_dir" -- -n | grep -E '/(c\+\+|g\+\+|gcc|cc) |cmake_link_script' || true)
if [ -n "$stale" ]; then
  echo "a second configure left $(echo "$stale" | wc -l) compile or link steps to do, e.g.:"
  echo "$stale" | head -3 | cut -c1-300
  exit 1
fi
echo "a second configure left nothing to build"
