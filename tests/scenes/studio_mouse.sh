#!/bin/sh
# The studio's widgets, for real, under xvfb-run: while a script holds the window open, xdotool
# clicks the Colour filter panel's Lightness slider near its right end. The horse of the last
# screenshot is lighter than that of the first, and the camera did not turn (the panels took
# the pointer).
#   studio_mouse.sh HERD PNG_PROBE DIR
set -eu
herd=$1
probe=$2
dir=$3
rm -rf "$dir"
mkdir -p "$dir"
printf 'toggle walk\nscreenshot before.png\nframes 400\nscreenshot after.png\n' > "$dir/hold.txt"
"$herd" studio --script "$dir/hold.txt" --out "$dir" --size 960x540 --texture-size 128 &
studio=$!
xdotool search --sync --onlyvisible --name '^herd studio$' >/dev/null
waited=0
while [ ! -e "$dir/before.png" ]; do
  [ $waited -lt 600 ] || { echo "the studio drew no frame"; exit 1; }
  sleep 0.1
  waited=$((waited + 1))
done
# The Lightness slider: the panel's first slider, 8..268 across, its row about 126 down.
xdotool mousemove 240 126 click 1
wait $studio
# "mean R G B" over the horse's body, and over the sky above it (which must not move).
body() { "$probe" "$1" --mean 620 200 760 260 | sed -n 's/^mean //p'; }
sky() { "$probe" "$1" --mean 420 10 940 40 | sed -n 's/^mean //p'; }
before=$(body "$dir/before.png")
after=$(body "$dir/after.png")
echo "the body before: $before; after: $after"
echo "$before $after" | awk '{ exit !($4 + $5 + $6 > $1 + $2 + $3 + 60) }' ||
  { echo "the click on Lightness did not lighten the horse"; exit 1; }
[ "$(sky "$dir/before.png")" = "$(sky "$dir/after.png")" ] || { echo "the click turned the camera"; exit 1; }
echo "the Lightness slider lightened the horse"
