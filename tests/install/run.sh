#!/usr/bin/env bash
# Installs the build in $1 into a temporary prefix, builds tests/install/ against it
# with find_package(mocapdb), makes a small database with the installed `mocapdb`
# command (synth, import, annotate) and runs the example on it.
set -euo pipefail
build="$1"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# The installed tree is the public API only: include/mocapdb/ and nothing beside
# it, and every project header a public header includes is itself installed.
leaked="$(find "$work/prefix/include" -mindepth 1 -maxdepth 1 ! -name mocapdb)"
[ -z "$leaked" ] || { echo "install: not part of the public API: $leaked" >&2; exit 1; }
for header in "$work/prefix/include/mocapdb"/*.h; do
  while read -r included; do
    [ -f "$work/prefix/include/$included" ] || {
      echo "install: $(basename "$header") includes \"$included\", which is not public" >&2
      exit 1
    }
  done < <(sed -n 's/^#include "\([^"]*\)".*/\1/p' "$header")
done
cmake -S "$here" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/consumer" -j2 >/dev/null
mocapdb="$work/prefix/bin/mocapdb"
"$mocapdb" synth "$work/corpus" --motions 4 --frames 300 --seed 3 >/dev/null
"$mocapdb" import "$work/db.mocap" "$work/corpus" >/dev/null
"$mocapdb" annotate "$work/db.mocap" "$work/corpus"/*.eaf >/dev/null
key="$(basename "$(ls "$work"/corpus/*.bvh | head -1)" .bvh)"
output="$("$work/consumer/example" "$work/db.mocap" "$key" 'Dribble=ForwardD')"
echo "$output"
grep -q '^selected ' <<<"$output"
