# Sourced by the timing scripts here: median_wall RUNS FACTOR COMMAND... prints the median
# wall time of RUNS runs of COMMAND (stdout and stderr discarded, its exit code ignored),
# in seconds times FACTOR (1000 for milliseconds), and after a slash the median CPU time
# (user + system). Both are measured around the command itself, with no wrapper process:
# the wall time from bash's EPOCHREALTIME, the CPU time from the children's rusage that
# bash's `times` reports (microseconds, printed to the millisecond). On a shared machine the
# wall time also counts the other processes' turns; the CPU time is what the command spends.

# The CPU seconds (user + system) of the shell's finished children in `times`'s output.
timing_children_cpu() {
  awk 'NR == 2 { gsub("s", ""); split($1, u, "m"); split($2, s, "m");
                 printf "%.6f", u[1] * 60 + u[2] + s[1] * 60 + s[2] }' "$1"
}

median_wall() {
  local runs=$1 factor=$2 walls=() cpus=()
  shift 2
  local before after
  before=$(mktemp)
  after=$(mktemp)
  for ((i = 0; i < runs; ++i)); do
    local start end cpu_before cpu_after
    times >"$before"  # in this shell (a subshell would report only its own children)
    start=$EPOCHREALTIME
    "$@" >/dev/null 2>&1 || true
    end=$EPOCHREALTIME
    times >"$after"
    cpu_before=$(timing_children_cpu "$before")
    cpu_after=$(timing_children_cpu "$after")
    walls+=("$(awk -v a="$start" -v b="$end" -v f="$factor" 'BEGIN { printf "%.3f", (b - a) * f }')")
    cpus+=("$(awk -v a="$cpu_before" -v b="$cpu_after" -v f="$factor" 'BEGIN { printf "%.3f", (b - a) * f }')")
  done
  rm -f "$before" "$after"
  local median='{ t[NR] = $1 } END { print t[int((NR + 1) / 2)] }'
  echo "$(printf '%s\n' "${walls[@]}" | sort -g | awk "$median") / $(printf '%s\n' "${cpus[@]}" | sort -g | awk "$median")"
}
