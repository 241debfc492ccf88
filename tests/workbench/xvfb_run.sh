#!/bin/sh
# xvfb_run.sh WxH COMMAND [ARG...]: runs COMMAND on a fresh Xvfb screen of WxH (24 bit) and
# exits with its status. The server picks its own display number (-displayfd: the first
# whose lock file /tmp/.X<N>-lock it can create), so two test runs on one machine never share
# a display, as two `xvfb-run -a` started together can (and xdotool would type into the other
# run's window). DISPLAY is set for COMMAND only; the server stops when it ends.
set -u
size=$1
shift
work=$(mktemp -d "${TMPDIR:-/tmp}/xvfb_run.XXXXXX") || exit 1
Xvfb -displayfd 3 -screen 0 "${size}x24" -nolisten tcp 3> "$work/display" \
    > "$work/xvfb.log" 2>&1 &
server=$!
stop() {
  kill "$server" 2> /dev/null
  wait "$server" 2> /dev/null
  rm -rf "$work"
}
trap 'stop; exit 1' HUP INT TERM
# The number is written once the server accepts connections.
i=0
while [ ! -s "$work/display" ] && kill -0 "$server" 2> /dev/null && [ $i -lt 300 ]; do
  sleep 0.1
  i=$((i + 1))
done
display=$(head -n 1 "$work/display" 2> /dev/null)
if [ -z "$display" ]; then
  echo "xvfb_run.sh: Xvfb did not start:" >&2
  cat "$work/xvfb.log" >&2
  stop
  exit 1
fi
DISPLAY=":$display" "$@"
status=$?
stop
exit $status
