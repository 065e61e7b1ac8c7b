#!/usr/bin/env bash
# Repeated `handflow bench` rounds on a noisy machine: each round runs every given binary on one
# thread and the first binary also on two, back to back, and prints the sum of node medians, the
# pairs per second and the 2/1-thread ratio; the last lines give the medians over the rounds (and
# each binary's sum against the first's, round by round). Compare within a round: a shared VM's
# speed drifts between rounds.
#
#   scripts/bench_rounds.sh [-r ROUNDS] [-f FRAMES] GRAPH [BINARY ...]
#   scripts/bench_rounds.sh -r 5 graphs/ng2014_stereo_ar.dataset.yaml build/handflow /tmp/old
#
# BINARY defaults to build/handflow. Output of each run: out/bench_rounds/<round>_<i>_<threads>.txt.
set -euo pipefail
rounds=3 frames=1500
while getopts "r:f:" opt; do
  case "$opt" in
    r) rounds="$OPTARG" ;;
    f) frames="$OPTARG" ;;
    *) echo "usage: $0 [-r ROUNDS] [-f FRAMES] GRAPH [BINARY ...]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [[ $# -lt 1 ]]; then
  echo "usage: $0 [-r ROUNDS] [-f FRAMES] GRAPH [BINARY ...]" >&2
  exit 2
fi
graph="$1"
shift
bins=("$@")
[[ ${#bins[@]} -gt 0 ]] || bins=(build/handflow)
[[ -f "$graph" ]] || { echo "$0: no graph file '$graph'" >&2; exit 1; }
for b in "${bins[@]}"; do
  [[ -x "$b" ]] || { echo "$0: '$b' is not an executable" >&2; exit 1; }
done
out=out/bench_rounds
mkdir -p "$out"

# "fps sum" from a bench output's summary line.
summary() {
  sed -n 's/.*threads, \([0-9.]*\) fps.*sum of node p50 \([0-9.]*\) us.*/\1 \2/p' "$1"
}
run() {  # binary threads file
  if ! "$1" bench "$graph" --frames "$frames" --warmup 50 --threads "$2" >"$3" 2>&1; then
    echo "$0: '$1 bench $graph --threads $2' failed; its output: $3" >&2
    exit 1
  fi
  [[ -n "$(summary "$3")" ]] || { echo "$0: no summary line in $3" >&2; exit 1; }
}

sums=()    # per binary: the sums of all rounds, space separated
ratios=""  # first binary: 2/1 threads per round
rel=()     # per binary: sum / first binary's sum per round
for ((r = 1; r <= rounds; ++r)); do
  line="round $r/$rounds:"
  for i in "${!bins[@]}"; do
    f="$out/${r}_${i}_1.txt"
    run "${bins[$i]}" 1 "$f"
    read -r fps sum <<<"$(summary "$f")"
    sums[$i]="${sums[$i]:-} $sum"
    [[ $i -eq 0 ]] && { fps1=$fps; sum0=$sum; }
    rel[$i]="${rel[$i]:-} $(awk -v a="$sum" -v b="$sum0" 'BEGIN { printf "%.3f", a / b }')"
    line+=" [${bins[$i]}] 1T sum ${sum} us, ${fps} fps;"
  done
  f="$out/${r}_0_2.txt"
  run "${bins[0]}" 2 "$f"
  read -r fps2 _ <<<"$(summary "$f")"
  ratio=$(awk -v a="$fps2" -v b="$fps1" 'BEGIN { printf "%.2f", a / b }')
  ratios+=" $ratio"
  echo "$line [${bins[0]}] 2T ${fps2} fps (${ratio}x)"
done

median() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk '{ v[NR] = $1 } END {
  if (NR % 2) print v[(NR + 1) / 2]; else printf "%.3f\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
for i in "${!bins[@]}"; do
  echo "median [${bins[$i]}]: 1T sum $(median <<<"${sums[$i]}") us, against the first $(median <<<"${rel[$i]}")"
done
echo "median [${bins[0]}]: 2T / 1T $(median <<<"$ratios")x"
