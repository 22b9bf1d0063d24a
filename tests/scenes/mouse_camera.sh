#!/bin/sh
# The window's mouse camera, for real, under xvfb-run: a windowed parade is dragged down (the eye
# rises and looks down on the field) and zoomed with xdotool while it runs. Its first saved frame,
# untouched, shows the sky across the top; its last shows the ground there.
#   mouse_camera.sh HERD PNG_PROBE DIR
set -eu
herd=$1
probe=$2
dir=$3
rm -rf "$dir"
"$herd" parade --window --frames 300 --out "$dir" --size 320x180 --texture-size 64 --horses 3 --quiet &
parade=$!
xdotool search --sync --onlyvisible --name '^herd parade$' >/dev/null
# Drag only once the window draws: frames land in DIR.partial as they are made.
waited=0
while [ ! -e "$dir.partial/frame_00010.png" ]; do
  [ $waited -lt 600 ] || { echo "the parade drew no frames"; exit 1; }
  sleep 0.1
  waited=$((waited + 1))
done
xdotool mousemove 160 90 mousedown 1
step=0
while [ $step -lt 10 ]; do
  xdotool mousemove_relative -- 0 12
  step=$((step + 1))
done
xdotool mouseup 1 click 4 click 4
wait $parade
# "mean R G B" of the top ten rows: the sky is bluer than it is green, the grass greener.
top() { "$probe" "$1" --mean 0 0 320 10 | sed -n 's/^mean //p'; }
first=$(top "$dir/frame_00000.png")
last=$(top "$dir/frame_00299.png")
echo "top of the first frame: $first; of the last: $last"
echo "$first" | awk '{ exit !($3 > $2) }' || { echo "the first frame shows no sky"; exit 1; }
echo "$last" | awk '{ exit !($2 > $3) }' || { echo "the drag did not turn the view down"; exit 1; }
echo "the mouse camera turned the view"
