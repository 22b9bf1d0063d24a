#!/bin/sh
# herd vary stopped half-way leaves nothing behind: no DIR, no DIR.partial, exit 1 with one line.
#   vary_interrupted.sh signal HERD DIR   SIGTERM once the second coat is written
#   vary_interrupted.sh full HERD DIR     a full disk, as a file size limit (RLIMIT_FSIZE)
mode=$1; herd=$2; dir=$3
rm -rf "$dir" "$dir.partial" "$dir.err"
if [ "$mode" = signal ]; then
  "$herd" vary --count 500 --texture-size 16 --out "$dir" >/dev/null 2>"$dir.err" &
  pid=$!
  i=0
  while [ ! -e "$dir.partial/horse_0001.png" ] && [ $i -lt 1200 ]; do sleep 0.1; i=$((i + 1)); done
  kill -TERM $pid
  wait $pid
  rc=$?
  expected="herd vary: stopped by signal; $dir not written"
else
  # Writes past 64 KiB fail with EFBIG (SIGXFSZ ignored, as a full disk fails a write).
  (trap '' XFSZ; ulimit -f 128; exec "$herd" vary --count 3 --texture-size 256 --out "$dir") >/dev/null 2>"$dir.err"
  rc=$?
  expected="cannot write"
fi
last=$(tail -n 1 "$dir.err")
echo "exit $rc: $last"
[ $rc -eq 1 ] || { echo "expected exit 1"; exit 1; }
case "$last" in *"$expected"*) ;; *) echo "expected: $expected"; exit 1 ;; esac
[ ! -e "$dir" ] && [ ! -e "$dir.partial" ] || { echo "left behind:"; ls -d "$dir"*; exit 1; }
echo "nothing left behind"
