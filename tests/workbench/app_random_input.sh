#!/usr/bin/env bash
# The workbench in a real GLFW window under random input (run on an Xvfb screen of its own,
# xvfb_run.sh, by app_random_input_test.cpp; needs xdotool and ImageMagick):
#   app_random_input.sh WORKBENCH DEMO_DIR OUT_DIR EVENTS SEED
# Opens DEMO_DIR in a 1280x800 window, sends EVENTS random events from bash's RANDOM seeded
# with SEED (clicks, drags, wheel, keys and resizes anywhere below the menu bar, and clicks
# aimed at the solver's Run / Step / Reset / Cancel / Play buttons, the dataset list, the
# stage combo and the weight sliders, so solves start, re-start and are cancelled), in
# batches of 100 events; after each batch the process must be alive, and its resident size
# is sampled. Then the window goes back to 1280x800, the root window is grabbed (every panel
# must hold drawn content) and File > Quit must end the process, with status 0, in 60 s.
# (xdotool's `click` waits ~100 ms, so clicks are mousedown + mouseup.)
# Writes OUT_DIR/result.txt, one "key value" per line: events_sent, alive (1/0), rss_kb_*
# samples, peak_rss_kb (VmHWM), panel_stddev_* per panel, exit_status. The menu bar is never
# clicked by the random events (File > Quit and the file dialogs are out of their reach).
set -u
wb=$1 demo=$2 out=$3 events=$4 seed=$5
cd "$out" || exit 2
result="$out/result.txt"
: > "$result"
say() { echo "$1 $2" >> "$result"; }
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat" 2>/dev/null || echo 0; }
# Until the process has caught up with its input: an idle window uses no CPU, so two
# consecutive half-seconds with under 2 ticks each mean every queued event has been drawn.
# A slow machine (a sanitizer build, a loaded CI host) can be many seconds behind the
# events xdotool sent; fixed sleeps then grab a stale frame or click a menu not yet open.
# Gives up after $2 seconds (a running playback never idles) and carries on.
wait_idle() {
  local pid=$1 limit=$(( ${2:-60} * 2 )) quiet=0 a b i
  a=$(cpu_ticks "$pid")
  for ((i = 0; i < limit && quiet < 2; i++)); do
    sleep 0.5; b=$(cpu_ticks "$pid")
    if [ $((b - a)) -lt 2 ]; then quiet=$((quiet + 1)); else quiet=0; fi
    a=$b
  done
}

"$wb" --backend glfw --size 1280x800 --no-autosave --demo-dir "$demo" "$demo" > workbench.log 2>&1 &
pid=$!
wid=$(timeout 120 xdotool search --sync --onlyvisible --name 'ViewAware Workbench' | head -1)
if [ -z "$wid" ]; then say events_sent 0; say alive 0; kill "$pid" 2>/dev/null; exit 1; fi
sleep 2

RANDOM=$seed
width=1280 height=800
keys=(Tab Return Escape space BackSpace Delete Left Right Up Down Home End Page_Up Page_Down
      a b c q w x z 0 1 5 9 period minus ctrl+a ctrl+c ctrl+v ctrl+z shift+Tab F1 F10)
# Aimed clicks (at 1280x800): Run, Step, Reset, Cancel, Play, the stage combo, dataset
# entries, live re-solve, the wf / wu / wp sliders, the inspector tabs, the 3D view.
aims=("22 410" "62 410" "110 410" "163 410" "26 433" "120 387" "115 90" "115 145" "115 200"
      "115 255" "18 517" "80 567" "80 590" "80 613" "835 402" "915 402" "1002 402" "1030 250")
# No subshells in the loop (forks are slow on a loaded machine): R and P are set in place.
rnd() { R=$(( (RANDOM * 32768 + RANDOM) % $1 )); }
point() { rnd "$width"; P="$R"; rnd $((height - 22)); P="$P $((22 + R))"; }

sent=0 batch=0
while [ "$sent" -lt "$events" ]; do
  script="$out/batch.xdo"
  : > "$script"
  n=0
  while [ $n -lt 100 ] && [ "$sent" -lt "$events" ]; do
    rnd 100; kind=$R
    if [ "$kind" -lt 30 ]; then
      point; echo "mousemove --window $wid $P" >> "$script"
      rnd 5; button=$([ "$R" -eq 0 ] && echo 3 || echo 1)
      printf 'mousedown %s\nmouseup %s\n' "$button" "$button" >> "$script"
    elif [ "$kind" -lt 45 ]; then
      point; echo "mousemove --window $wid $P" >> "$script"
      echo "mousedown 1" >> "$script"
      for _ in 1 2 3; do
        point; echo "mousemove --window $wid $P" >> "$script"; echo "sleep 0.01" >> "$script"
      done
      echo "mouseup 1" >> "$script"
    elif [ "$kind" -lt 55 ]; then
      point; echo "mousemove --window $wid $P" >> "$script"
      rnd 4; repeat=$((1 + R)); rnd 2
      for _ in $(seq $repeat); do printf 'mousedown %s\nmouseup %s\n' $((4 + R)) $((4 + R)) >> "$script"; done
    elif [ "$kind" -lt 72 ]; then
      rnd ${#keys[@]}; echo "key --delay 2 ${keys[$R]}" >> "$script"
    elif [ "$kind" -lt 77 ]; then
      rnd 641; width=$((640 + R)); rnd 321; height=$((480 + R))
      echo "windowsize $wid $width $height" >> "$script"
      echo "sleep 0.05" >> "$script"
    else
      if [ "$width" -ne 1280 ] || [ "$height" -ne 800 ]; then
        width=1280 height=800
        echo "windowsize $wid 1280 800" >> "$script"
        echo "sleep 0.05" >> "$script"
      fi
      rnd ${#aims[@]}; read -r ax ay <<< "${aims[$R]}"
      echo "mousemove --window $wid $ax $ay" >> "$script"
      rnd 3
      if [ "$R" -eq 0 ]; then  # drag a slider or the 3D view sideways
        rnd 121; tx=$((ax + R - 60)); [ "$tx" -ge 0 ] || tx=0
        echo "mousedown 1" >> "$script"
        echo "mousemove --window $wid $tx $ay" >> "$script"
        echo "sleep 0.02" >> "$script"
        echo "mouseup 1" >> "$script"
      else
        printf 'mousedown 1\nmouseup 1\n' >> "$script"
      fi
    fi
    rnd 10; echo "sleep 0.00$R" >> "$script"
    n=$((n + 1)) sent=$((sent + 1))
  done
  xdotool "$script" 2>> xdotool.log
  batch=$((batch + 1))
  wait_idle "$pid" 30  # the batch is handled, not only queued, before the next one
  if ! kill -0 "$pid" 2>/dev/null; then
    say events_sent "$sent"; say alive 0
    wait "$pid"; say exit_status $?
    exit 1
  fi
  say "rss_kb_$sent" "$(awk '/VmRSS/ {print $2}' /proc/$pid/status)"
done
say events_sent "$sent"
say alive 1
say peak_rss_kb "$(awk '/VmHWM/ {print $2}' /proc/$pid/status)"

# Back to 1280x800, the pointer parked on the status bar; every panel must be drawn.
wait_idle "$pid" 120
# Escape closes menus, dialogs and the error popup (one error at a time).
xdotool windowsize "$wid" 1280 800 mousemove --window "$wid" 640 790
for _ in 1 2 3 4 5 6; do xdotool key Escape; sleep 0.2; done
sleep 3; wait_idle "$pid" 60
import -window root root.png
# Each region spans a whole panel, title bar included: random wheel and drags may leave a
# view on empty space (the 3D camera far away, a plot scrolled past its data), but a panel
# that is drawn has its title and frame; one that is not is flat.
regions=("dataset 2 22 240 340" "solver 2 354 240 760" "image 247 22 790 430"
         "energy 247 442 790 760" "scene3d 797 22 1278 360" "inspector 797 367 1278 760")
for r in "${regions[@]}"; do
  read -r name x0 y0 x1 y1 <<< "$r"
  value=$(convert root.png -crop "$((x1 - x0))x$((y1 - y0))+$x0+$y0" -colorspace gray \
          -format '%[fx:standard_deviation*255]' info:)
  say "panel_stddev_$name" "$value"
done

# File > Quit (the menu's last item); a hung or wedged UI does not get there.
xdotool mousemove --window "$wid" 25 9 sleep 0.3 click 1 sleep 1; wait_idle "$pid" 30
import -window root menu.png
xdotool mousemove --window "$wid" 40 "${QUIT_Y:-144}" sleep 0.3; wait_idle "$pid" 30
xdotool click 1
# Random drags may have left unsaved edits: Quit then asks first, and D discards them.
for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$pid" 2>/dev/null; then
  wait_idle "$pid" 30; import -window root question.png; xdotool key d
fi
for _ in $(seq 600); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$pid" 2>/dev/null; then
  say exit_status hung
  kill -9 "$pid"
  exit 1
fi
wait "$pid"
say exit_status $?
