# Sourced by the timing scripts here: median_wall RUNS FACTOR COMMAND... prints the median
# wall time of RUNS runs of COMMAND (stdout and stderr discarded, its exit code ignored),
# in seconds times FACTOR (1000 for milliseconds), from bash's EPOCHREALTIME, and after a
# slash the median CPU time (user + system, /usr/bin/time, 10 ms resolution): on a shared
# machine the wall time also counts the other processes' turns.
median_wall() {
  local runs=$1 factor=$2 walls=() cpus=()
  shift 2
  local cpu_file
  cpu_file=$(mktemp)
  for ((i = 0; i < runs; ++i)); do
    local start=$EPOCHREALTIME
    /usr/bin/time -f "%U %S" -o "$cpu_file" "$@" >/dev/null 2>&1 || true
    local end=$EPOCHREALTIME
    walls+=("$(awk -v a="$start" -v b="$end" -v f="$factor" 'BEGIN { printf "%.3f", (b - a) * f }')")
    cpus+=("$(awk -v f="$factor" '{ printf "%.3f", ($1 + $2) * f }' "$cpu_file")")
  done
  rm -f "$cpu_file"
  local median='{ t[NR] = $1 } END { print t[int((NR + 1) / 2)] }'
  echo "$(printf '%s\n' "${walls[@]}" | sort -g | awk "$median") / $(printf '%s\n' "${cpus[@]}" | sort -g | awk "$median")"
}
