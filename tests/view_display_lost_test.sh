#!/bin/sh
# `relume view` loses its display while it runs (the X server is killed): it must end with exit code 3
# and its own message, not Xlib's exit(1), a hang or a crash. $1: relume, $2: a scene.
set -u
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
Xvfb -displayfd 5 -screen 0 800x600x24 5>"$work/display" 2>/dev/null &
server=$!
i=0
while [ ! -s "$work/display" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
[ -s "$work/display" ] || { echo "Xvfb did not start"; kill $server; exit 1; }
DISPLAY=":$(head -n1 "$work/display")" "$1" view "$2" >"$work/log" 2>&1 &
viewer=$!
sleep "${RELUME_VIEW_DRAWING_AFTER_S:-4}"  # drawing by now (the first frame takes about a second on lavapipe)
kill $server
wait $viewer
rc=$?
cat "$work/log"
[ $rc -eq 3 ] || { echo "exit code $rc, expected 3"; exit 1; }
grep -q "relume view: GPU or driver error: the connection to the display was lost" "$work/log" ||
  { echo "no message saying the display was lost"; exit 1; }
