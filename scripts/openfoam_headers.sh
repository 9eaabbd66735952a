#!/usr/bin/env bash
# Fetches the OpenFOAM v1912 headers that Debian ships only in its source package, and
# lays them out as OpenFOAM's own build does (each library's headers flattened into
# lnInclude/). Usage: openfoam_headers.sh DEST. Prints nothing on success but the path;
# exits non-zero with a reason when the source package cannot be fetched.
set -euo pipefail
dest=$1
libraries=(OpenFOAM finiteVolume meshTools OSspecific/POSIX)
[ -f "$dest/.complete" ] && exit 0

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if ! (cd "$work" && apt-get source --download-only -q openfoam >"$work/apt.log" 2>&1); then
  echo "openfoam_headers: 'apt-get source openfoam' failed (no deb-src entry, or no network to Debian's" >&2
  echo "archive; scripts/setup.sh adds the entry). Its output:" >&2
  tail -5 "$work/apt.log" >&2
  exit 1
fi
tarball=$(ls "$work"/openfoam_*.orig.tar.*)
top=$( (tar -tf "$tarball" || true) | head -1 | cut -d/ -f1)  # tar stops early on the closed pipe
patterns=()
for lib in "${libraries[@]}"; do patterns+=("$top/src/$lib/*"); done
tar -xf "$tarball" -C "$work" --wildcards "${patterns[@]}"

rm -rf "$dest"
mkdir -p "$dest"
mv "$work/$top/src" "$dest/src"
for lib in "${libraries[@]}"; do
  dir="$dest/src/$lib"
  mkdir -p "$dir/lnInclude"
  find "$dir" -path "$dir/lnInclude" -prune -o -type f \( -name '*.H' -o -name '*.C' -o -name '*.h' -o -name '*.hxx' \) \
    -exec ln -sf -t "$dir/lnInclude" {} +
done
touch "$dest/.complete"
