#!/usr/bin/env bash
# The dds bridge against raw Cyclone DDS and Cyclone's ddsperf, between two processes on this machine,
# at 1 KB, 1 MB and 6 MB (a 1920x1080 bgr8 frame is 6 220 800 bytes). Prints the markdown table of
# docs/benchmarks.md section 11; raw logs go to $OUT (default /tmp/pipekit-bench-dds).
#
#   bench/dds/run.sh                   # BUILD=build-release by default (needs bench_dds, pipe-run, the dds plugin)
#   BUILD=build bench/dds/run.sh
#   N_6MB=400 bench/dds/run.sh          # more samples per throughput run
#   REPS=9 bench/dds/run.sh             # raw and pipekit throughput runs per size (medians compared; default 5)
#
# Every side uses the same Cyclone configuration: the one dds_publisher and dds_subscriber generate by
# default (loopback only, unicast discovery, 64 kB messages, up to 8 MB socket buffers), printed by
# `bench_dds config` and handed to ddsperf through CYCLONEDDS_URI.
#
# Throughput: a reliable keep-all writer sends N samples as fast as the reader takes them; the reader
# reports samples/s between its first and last sample.
#   ddsperf       ddsperf pub (topic KS: sequence of octets)  -> ddsperf sub
#   raw           bench_dds raw-pub (sensor_msgs/Image)       -> bench_dds raw-sub
#   pipekit       bench_dds node-pub (the dds_publisher node) -> pipe-run: dds_subscriber -> null_sink
# Round trip: one sample out, wait for it to come back, N times (after a warm-up).
#   ddsperf       ddsperf ping -> ddsperf pong
#   raw           bench_dds ping -> bench_dds raw-pong
#   pipekit       bench_dds ping -> pipe-run: dds_subscriber -> dds_publisher (the pong is a pipeline)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${BUILD:-$ROOT/build-release}"
[[ "$BUILD" = /* ]] || BUILD="$ROOT/$BUILD"
OUT="${OUT:-${TMPDIR:-/tmp}/pipekit-bench-dds}"
BENCH="$BUILD/bin/bench_dds"
PIPE_RUN="$BUILD/bin/pipe-run"
for f in "$BENCH" "$PIPE_RUN"; do [[ -x "$f" ]] || { echo "run.sh: $f is missing; build bench_dds and pipe-run" >&2; exit 2; }; done
command -v ddsperf >/dev/null || { echo "run.sh: ddsperf is missing (Debian: cyclonedds-tools)" >&2; exit 2; }
mkdir -p "$OUT"
rm -f "$OUT/throughput_runs.log"
export PIPEKIT_CACHE_DIR="$OUT/plugin-cache"

DOMAIN=$(( 100 + $$ % 100 ))
export CYCLONEDDS_URI="$("$BENCH" config "$DOMAIN")"

sizes=(1024 1048576 6220800)
names=("1 KB" "1 MB" "6 MB (1080p bgr8)")
declare -A N_TPUT=([1024]=${N_1KB:-20000} [1048576]=${N_1MB:-1000} [6220800]=${N_6MB:-200})
declare -A N_RTT=([1024]=${R_1KB:-2000} [1048576]=${R_1MB:-300} [6220800]=${R_6MB:-100})

sub_yaml() {  # topic count
  cat > "$OUT/sub.yaml" <<YAML
pipekit: 1
nodes:
  sub: {type: dds_subscriber, params: {topic: $1, message: sensor_msgs/msg/Image, domain_id: $DOMAIN, history_depth: 0, count: $2, timeout_s: 30}}
  sink: {type: null_sink, inputs: {in: sub.image}, params: {expect: $2}}
YAML
}
pong_yaml() {  # topic
  cat > "$OUT/pong.yaml" <<YAML
pipekit: 1
nodes:
  sub: {type: dds_subscriber, params: {topic: $1, message: sensor_msgs/msg/Image, domain_id: $DOMAIN, history_depth: 0, timeout_s: 30}}
  pub: {type: dds_publisher, inputs: {image: sub.image}, params: {topic: $1_back, message: sensor_msgs/msg/Image, domain_id: $DOMAIN, history_depth: 0, max_blocking_s: 30}}
YAML
}

# ddsperf sub prints one line a second: "... size N total T lost L delta D lost L rate R kS/s M Mb/s ...";
# samples/s = M Mb/s / (8 x N), the median over the seconds with data, leaving out the first and the last
# (partial) second.
ddsperf_tput() {  # bytes -> samples/s MB/s
  local log="$OUT/ddsperf_sub_$1.log"
  ddsperf -i "$DOMAIN" -D 9 sub > "$log" 2>&1 &
  local sub=$!
  sleep 1
  ddsperf -i "$DOMAIN" -D 6 -k all pub size "$1" > "$OUT/ddsperf_pub_$1.log" 2>&1 || true
  wait "$sub" || true
  grep " size $1 " "$log" | awk -v size="$1" '{for(i=1;i<=NF;i++){if($i=="delta"){d=$(i+1)} if($i=="Mb/s"){m=$(i-1); break}} if (d>0) print m}' |
    sed '1d;$d' | sort -g | awk -v size="$1" '{v[NR]=$1} END {if (NR==0) {print "- -"; exit} m=v[int((NR+1)/2)]; printf "%.1f %.1f\n", m*1e6/8/size, m/8}'
}
# ddsperf ping prints one line a second: "... size N mean Aus min Bus 50% Cus 90% Dus 99% Eus max Fus cnt K";
# the median and p99 of the last full second.
ddsperf_rtt() {  # bytes -> median p99 [us]
  local log="$OUT/ddsperf_ping_$1.log"
  ddsperf -i "$DOMAIN" -D 9 pong > "$OUT/ddsperf_pong_$1.log" 2>&1 &
  local pong=$!
  sleep 1
  ddsperf -i "$DOMAIN" -D 6 ping size "$1" > "$log" 2>&1 || true
  wait "$pong" || true
  grep "50%" "$log" | tail -1 | sed 's/us//g' | awk '{for(i=1;i<=NF;i++){if($i=="50%"){m=$(i+1)} if($i=="99%"){p=$(i+1)}} printf "%.0f %.0f\n", m, p}'
}

rows_tput=()
rows_rtt=()
for i in 0 1 2; do
  b=${sizes[$i]}
  n=${N_TPUT[$b]}
  r=${N_RTT[$b]}
  topic="/bench/s$b"
  # --- throughput
  read -r dp_rate dp_mb < <(ddsperf_tput "$b")
  # Raw and pipekit alternate REPS times (default 5) and the medians are compared: on this machine one
  # throughput run can differ from the next by 30 % or more, idle or not.
  raw_rates=(); pk_rates=()
  for ((rep = 0; rep < ${REPS:-5}; rep++)); do
    "$BENCH" raw-sub "$DOMAIN" "$topic" "$n" > "$OUT/raw_sub_$b.log" 2>&1 &
    sp=$!; sleep 0.5
    "$BENCH" raw-pub "$DOMAIN" "$topic" "$b" "$n" > "$OUT/raw_pub_$b.log" 2>&1
    wait "$sp"
    raw_rates+=("$(sed -n 's/.*: \([0-9.]*\) samples\/s, \([0-9.]*\) MB\/s/\1/p' "$OUT/raw_sub_$b.log")")
    sub_yaml "$topic" "$n"
    "$PIPE_RUN" "$OUT/sub.yaml" > "$OUT/pipekit_sub_$b.log" 2>&1 &
    sp=$!; sleep 0.5
    "$BENCH" node-pub "$DOMAIN" "$topic" "$b" "$n" > "$OUT/node_pub_$b.log" 2>&1
    wait "$sp"
    pk_rates+=("$(sed -n 's/.*; \([0-9.]*\) samples\/s.*/\1/p' "$OUT/pipekit_sub_$b.log")")
  done
  echo "throughput $b: raw ${raw_rates[*]}; pipekit ${pk_rates[*]}" >> "$OUT/throughput_runs.log"
  raw_rate=$(printf '%s\n' "${raw_rates[@]}" | sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}')
  pk_rate=$(printf '%s\n' "${pk_rates[@]}" | sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}')
  raw_mb=$(awk -v r="$raw_rate" -v b="$b" 'BEGIN {printf "%.1f", r * b / 1e6}')
  pk_mb=$(awk -v r="$pk_rate" -v b="$b" 'BEGIN {printf "%.1f", r * b / 1e6}')
  over=$(awk -v r="$raw_rate" -v p="$pk_rate" 'BEGIN {printf "%+.1f %%", (r/p - 1) * 100}')
  rows_tput+=("| ${names[$i]} | $dp_rate ($dp_mb MB/s) | $raw_rate ($raw_mb MB/s) | $pk_rate ($pk_mb MB/s) | $over |")
  # --- round trip
  read -r dp_med dp_p99 < <(ddsperf_rtt "$b")
  "$BENCH" raw-pong "$DOMAIN" "$topic" > "$OUT/raw_pong_$b.log" 2>&1 &
  pp=$!; sleep 0.5
  "$BENCH" ping "$DOMAIN" "$topic" "$b" "$r" > "$OUT/ping_raw_$b.log" 2>&1
  wait "$pp"
  pong_yaml "$topic"
  "$PIPE_RUN" "$OUT/pong.yaml" > "$OUT/pipekit_pong_$b.log" 2>&1 &
  pp=$!; sleep 0.5
  "$BENCH" ping "$DOMAIN" "$topic" "$b" "$r" > "$OUT/ping_pipekit_$b.log" 2>&1
  wait "$pp"
  raw_med=$(sed -n 's/.*median \([0-9.]*\) .*/\1/p' "$OUT/ping_raw_$b.log"); raw_p99=$(sed -n 's/.*p99 \([0-9.]*\) .*/\1/p' "$OUT/ping_raw_$b.log")
  pk_med=$(sed -n 's/.*median \([0-9.]*\) .*/\1/p' "$OUT/ping_pipekit_$b.log"); pk_p99=$(sed -n 's/.*p99 \([0-9.]*\) .*/\1/p' "$OUT/ping_pipekit_$b.log")
  rover=$(awk -v r="$raw_med" -v p="$pk_med" 'BEGIN {printf "%+.1f %%", (p/r - 1) * 100}')
  rows_rtt+=("| ${names[$i]} | $dp_med / $dp_p99 | $raw_med / $raw_p99 | $pk_med / $pk_p99 | $rover |")
done

{
  echo "Throughput, samples/s (MB/s), reliable, keep all:"
  echo
  echo "| message | ddsperf | raw Cyclone | pipekit | pipekit's overhead |"
  echo "|---|---|---|---|---|"
  printf '%s\n' "${rows_tput[@]}"
  echo
  echo "Round trip, median / p99 [us]:"
  echo
  echo "| message | ddsperf ping-pong | raw ping, raw pong | raw ping, pipekit pong | pipekit's overhead (median) |"
  echo "|---|---|---|---|---|"
  printf '%s\n' "${rows_rtt[@]}"
} | tee "$OUT/summary.md"
