#!/bin/sh
# A run stopped half-way leaves its output folder as it was: no DIR (or an existing DIR with only
# what it held before), no DIR.partial, exit 1 with one line naming the reason.
#   interrupted_run.sh vary_signal HERD DIR    herd vary, SIGTERM once the second coat is written
#   interrupted_run.sh vary_full HERD DIR      herd vary on a full disk (a file size limit, RLIMIT_FSIZE)
#   interrupted_run.sh parade_full HERD DIR    herd parade on a full disk, into an existing DIR
mode=$1; herd=$2; dir=$3
rm -rf "$dir" "$dir.partial" "$dir.err"
# A file written past BLOCKS × 512 bytes fails with EFBIG (SIGXFSZ ignored), as a full disk fails a write.
full_disk() { blocks=$1; shift; (trap '' XFSZ; ulimit -f "$blocks"; exec "$herd" "$@") >/dev/null 2>"$dir.err"; }
case "$mode" in
  vary_signal)
    "$herd" vary --count 500 --texture-size 16 --out "$dir" >/dev/null 2>"$dir.err" &
    pid=$!
    i=0
    while [ ! -e "$dir.partial/horse_0001.png" ] && [ $i -lt 1200 ]; do sleep 0.1; i=$((i + 1)); done
    kill -TERM $pid
    wait $pid
    rc=$?
    expected="herd vary: stopped by signal; $dir not written" ;;
  vary_full)
    full_disk 128 vary --count 3 --texture-size 256 --out "$dir"
    rc=$?
    expected="cannot write" ;;
  parade_full)
    mkdir -p "$dir" && echo kept > "$dir/earlier.txt"
    full_disk 8 parade --headless --frames 3 --size 320x180 --texture-size 64 --horses 2 --out "$dir"
    rc=$?
    expected="cannot write" ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
last=$(tail -n 1 "$dir.err")
echo "exit $rc: $last"
[ $rc -eq 1 ] || { echo "expected exit 1"; exit 1; }
case "$last" in *"$expected"*) ;; *) echo "expected: $expected"; exit 1 ;; esac
[ ! -e "$dir.partial" ] || { echo "left behind: $dir.partial"; exit 1; }
if [ "$mode" = parade_full ]; then
  [ "$(ls "$dir")" = earlier.txt ] || { echo "$dir changed:"; ls "$dir"; exit 1; }
else
  [ ! -e "$dir" ] || { echo "left behind: $dir"; exit 1; }
fi
echo "nothing left behind"
