#!/usr/bin/env bash
# Installs every Debian package the project needs (if missing) and builds into build/.
# Further package lists given as arguments are installed too (run_tests.sh: the suite's).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mapfile -t packages < <(grep -h -v -e '^#' -e '^$' "$root/scripts/packages.txt" "$@")

sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"

# Debian ships OpenFOAM's headers only in its source package, which the build fetches
# (cfd_proc/openfoam/openfoam.cmake): add a deb-src entry of our own, from the system's
# first entry, if there is none. The system's own files are left as they are.
src_entry=/etc/apt/sources.list.d/cfddem-src.sources
need_update=0
if ! grep -rqs -e '^Types:.*deb-src' -e '^deb-src ' /etc/apt/sources.list /etc/apt/sources.list.d/; then
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    awk 'BEGIN { RS = "" } NR == 1 { print }' /etc/apt/sources.list.d/debian.sources |
      sed 's/^Types:.*/Types: deb-src/' | $sudo_cmd tee "$src_entry" >/dev/null
  else
    grep '^deb ' /etc/apt/sources.list | head -1 | sed 's/^deb /deb-src /' |
      $sudo_cmd tee "${src_entry%.sources}.list" >/dev/null
  fi
  echo "setup: added a Debian source-package entry ($src_entry) for OpenFOAM's headers"
  need_update=1
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ] || [ $need_update -eq 1 ]; then
  $sudo_cmd apt-get update -q
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$root/build" -j2

# The results package (python/cfddem) for Debian's Python, so that `import cfddem` works
# in a notebook or a script from anywhere: a .pth file naming this checkout's python/.
site=$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')
if [ "$(cat "$site/cfddem.pth" 2>/dev/null)" != "$root/python" ]; then
  $sudo_cmd mkdir -p "$site"
  echo "$root/python" | $sudo_cmd tee "$site/cfddem.pth" >/dev/null
  echo "setup: the Python package cfddem ($root/python) is importable by /usr/bin/python3"
fi
