#!/bin/sh
# The README's walk pictures: `docs/walk_pictures.sh HERD OUT_DIR` runs `HERD studio` (under
# xvfb-run when there is no display) on docs/walk.txt and cuts the horse out of each screenshot:
# OUT_DIR/walk_side.png (frame 0 of the walk, side view) and OUT_DIR/walk_strip.png (eight frames
# of one stride, left to right and top to bottom). Needs oiiotool (openimageio-tools).
set -eu
herd=$1
out=$2
here=$(dirname "$0")
shots=$(mktemp -d)
trap 'rm -rf "$shots"' EXIT
run=""
[ -n "${DISPLAY:-}" ] || run="xvfb-run -a"
$run "$herd" studio --script "$here/walk.txt" --size 960x540 --out "$shots/frames"
# The horse stands in the view right of the panels; this box holds it over the whole stride.
box=480x370+440+90
strip=""
for frame in 0 16 33 49 65 81 98 114; do
  oiiotool "$shots/frames/frame_$frame.png" --cut "$box" -o "$shots/cut_$frame.png"
  strip="$strip $shots/cut_$frame.png"
done
mkdir -p "$out"
cp "$shots/cut_0.png" "$out/walk_side.png"
# shellcheck disable=SC2086
oiiotool $strip --mosaic 4x2 -o "$out/walk_strip.png"
