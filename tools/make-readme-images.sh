#!/bin/sh
# Regenerates the pictures README.md shows, from a built tree (cmake --build build first):
#   docs/images/demo.png       what `relume demo` writes (dusk, frame 0)
#   docs/images/demo-night.png, demo-day.png   frames 4 and 10 of its day
#   docs/images/paper-map.png  the paper's own map and sprites (read in place from ../shared), lit by Relume
# Usage: tools/make-readme-images.sh [BUILD_DIR]   (default: build)
set -eu
repo=$(cd "$(dirname "$0")/.." && pwd)
relume="$(cd "${1:-$repo/build}" && pwd)/cli/relume"
[ -x "$relume" ] || { echo "make-readme-images: $relume is not built (cmake --build build)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$repo/docs/images"
"$relume" demo --out "$work/demo.png" --no-window --quiet >/dev/null
cp "$work/demo.png" "$repo/docs/images/demo.png"
cp "$work/demo/frames/frame-0004.png" "$repo/docs/images/demo-night.png"
cp "$work/demo/frames/frame-0010.png" "$repo/docs/images/demo-day.png"
"$relume" render "$repo/../shared/seed-assets/maps/testMap.yaml" --out "$work/paper-map.png" --quiet >/dev/null
cp "$work/paper-map.png" "$repo/docs/images/paper-map.png"
ls -l "$repo/docs/images"
