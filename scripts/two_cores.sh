#!/usr/bin/env bash
# What two cores give at most, beside what a team of two threads gets: whole `gouge dem`
# processes on the paper scene (L = H = 96, 9527 grains, RBC I = 1e-2, N = 1e-4, strain 0.15;
# the sample from the cache, settling and writing included), in turn: one one-thread process
# alone, two started together, one two-thread process, and one one-thread process pinned to
# each core (taskset: a team of two runs at its slower core's pace). Prints each round's wall
# seconds, then the medians (min-max) of the pair / alone and alone / two-threads ratios, and
# of the slower pinned core's time over the faster's, round by round.
# Usage: scripts/two_cores.sh [ROUNDS] [GOUGE]   (~15 s a round; stop other work first)
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-6}
gouge=$(realpath "${2:-build/coupling/gouge}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/scene.toml" <<'EOF'
[layer]
length = 96
thickness = 96
[loading]
mode = "rate"
normal_stress = 1e-4
inertial_number = 1e-2
[run]
strain = 0.15
seed = 1
EOF
run() { "$gouge" dem "$work/scene.toml" -o "$work/$1.h5" --threads "$2" > /dev/null 2>&1; }
seconds() {  # wall seconds of the command given
  local t0 t1
  t0=$(date +%s.%N)
  "$@"
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f\n", b - a }'
}
pair() { run b 1 & run c 1; wait; }
pinned() { taskset -c "$1" "$gouge" dem "$work/scene.toml" -o "$work/core$1.h5" --threads 1 > /dev/null 2>&1; }
run warm 1  # the sample's preparation (cached) and the page cache
echo "# $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; $("$gouge" --version 2>/dev/null | head -1)"
echo "round  alone_s  pair_s  two_threads_s  core0_s  core1_s"
ratios=()
for ((k = 1; k <= rounds; ++k)); do
  alone=$(seconds run a 1)
  together=$(seconds pair)
  team=$(seconds run d 2)
  core0=$(seconds pinned 0)
  core1=$(seconds pinned 1)
  printf "%5d  %7.3f  %6.3f  %13.3f  %7.3f  %7.3f\n" "$k" "$alone" "$together" "$team" "$core0" "$core1"
  ratios+=("$alone $together $team $core0 $core1")
done
printf '%s\n' "${ratios[@]}" | /usr/bin/python3 -c '
import statistics, sys
rows = [list(map(float, line.split())) for line in sys.stdin if line.strip()]
side = [p / a for a, p, t, c0, c1 in rows]
team = [a / t for a, p, t, c0, c1 in rows]
cores = [max(c0, c1) / min(c0, c1) for a, p, t, c0, c1 in rows]
print(f"two processes side by side / one alone  {len(rows):5d}  {statistics.median(side):.3f} ({min(side):.3f}-{max(side):.3f})")
print(f"one alone / one two-thread process      {len(rows):5d}  {statistics.median(team):.3f} ({min(team):.3f}-{max(team):.3f})")
print(f"slower pinned core / faster pinned core  {len(rows):5d}  {statistics.median(cores):.3f} ({min(cores):.3f}-{max(cores):.3f})")
'
