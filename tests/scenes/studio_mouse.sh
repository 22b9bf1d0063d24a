#!/bin/sh
# The studio's widgets and camera, for real, under xvfb-run: while a script holds the window open,
# xdotool clicks the Colour filter panel's Lightness slider near its right end, then drags in the
# 3D view. The click lightens the horse and leaves the camera as it was (the panels take the
# pointer); the drag turns the camera down onto the ground.
#   studio_mouse.sh HERD PNG_PROBE DIR
set -eu
herd=$1
probe=$2
dir=$3
rm -rf "$dir"
mkdir -p "$dir"
printf 'toggle walk\nscreenshot before.png\nframes 300\nscreenshot clicked.png\nframes 300\nscreenshot after.png\n' \
  > "$dir/hold.txt"
"$herd" studio --script "$dir/hold.txt" --out "$dir" --size 960x540 --texture-size 128 &
studio=$!
xdotool search --sync --onlyvisible --name '^herd studio$' >/dev/null
# Waits until the studio has written $1.
written() {
  waited=0
  while [ ! -e "$dir/$1" ]; do
    [ $waited -lt 900 ] || { echo "the studio did not write $1"; exit 1; }
    sleep 0.1
    waited=$((waited + 1))
  done
}
written before.png
# The Lightness slider: the panel's first slider, 8..268 across, its row about 126 down.
xdotool mousemove 240 126 click 1
written clicked.png
# A drag down the view: the eye rises and looks down.
xdotool mousemove 680 120 mousedown 1
step=0
while [ $step -lt 30 ]; do
  xdotool mousemove_relative -- 0 12
  step=$((step + 1))
done
xdotool mouseup 1
wait $studio
# "mean R G B" over the horse's body, and over the view's top rows (sky, bluer than green).
body() { "$probe" "$1" --mean 620 200 760 260 | sed -n 's/^mean //p'; }
top() { "$probe" "$1" --mean 420 10 940 40 | sed -n 's/^mean //p'; }
echo "the body before: $(body "$dir/before.png"); clicked: $(body "$dir/clicked.png")"
echo "$(body "$dir/before.png") $(body "$dir/clicked.png")" | awk '{ exit !($4 + $5 + $6 > $1 + $2 + $3 + 60) }' ||
  { echo "the click on Lightness did not lighten the horse"; exit 1; }
[ "$(top "$dir/before.png")" = "$(top "$dir/clicked.png")" ] || { echo "the click turned the camera"; exit 1; }
echo "the top of the view clicked: $(top "$dir/clicked.png"); after the drag: $(top "$dir/after.png")"
top "$dir/clicked.png" | awk '{ exit !($3 > $2) }' || { echo "the view shows no sky at the top"; exit 1; }
top "$dir/after.png" | awk '{ exit !($2 > $3) }' || { echo "the drag did not turn the view down"; exit 1; }
echo "the Lightness slider lightened the horse and the drag turned the view"
