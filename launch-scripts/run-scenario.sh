#!/usr/bin/env bash
# Runs one closed-loop scenario end to end on simulated time and writes what
# it did: the simulated ship (vessel-sim, publishing /clock) → NMEA over UDP →
# the whole vessel graph (run-vessel.sh, every node with --use-sim-time) →
# rudder orders back to the ship, with a recorder (vessel-bag record
# --use-sim-time) on every topic; a shore post (shore-post, on the same
# simulated time) takes command through vessel-link and engages track
# control as soon as the approach checks accept it, and keeps its heartbeat
# going for the whole voyage (without it the vessel would enter its minimal
# risk condition after vessel_link's link_timeout_s).
#
#   run-scenario.sh SCENARIO OUTDIR [--params-dir DIR] [--rate X]
#                   [--duration S] [--bin-dir DIR] [--domain ID] [--no-engage]
#                   [--topics "T1 T2 ..."] [--watch] [--shore-exec SCRIPT]
#
# OUTDIR gets: bag/ (rosbag2, MCAP), summary.json (vessel-bag summary: XTE
# RMS/max, seed 001 deviation, alerts with raised/cleared times, modes, …),
# track.svg (vessel-bag plot), resources.json (CPU time and peak memory of
# every process), logs/ (every process's log).
#
# --params-dir: the vessel graph's parameter files (default
#   launch-scripts/params/default; its planner.yaml names the route).
# --rate: simulated seconds per real second (default 10).
# --duration: simulated seconds, instead of the scenario's duration_s.
# --bin-dir: where the binaries are (default target/release, built if missing).
# --watch: print the watch (usv-echo: position, mode, XTE, rudder, alerts)
#   once a second of real time while the ship sails, and its summary at the end.
# --topics: record only these topics (names as in the topic table), not all.
# --shore-exec: shore-post commands for the operator after engaging (e.g.
#   "wait-alert cpa/272000001 active; retry 30 proposal 272000001 starboard").
# --domain: ROS_DOMAIN_ID (default $ROS_DOMAIN_ID or 42); the NMEA port is
#   derived from it, so scenarios on different domains can run side by side.
#
# DDS stays on loopback: inside a network namespace of its own when root
# (or the one the caller runs in, USV_NETNS), else participants restricted
# to 127.0.0.1.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
. "$here/netns.sh"

usage() { sed -n '2,33p' "$0"; }
[ $# -ge 2 ] || { usage >&2; exit 2; }
scenario=$(realpath "$1"); outdir=$2; shift 2
params_dir="$here/params/default"
rate=10
duration=""
bin_dir=""
domain=${ROS_DOMAIN_ID:-42}
engage=yes
topics=""
watch=""
shore_exec=""
while [ $# -gt 0 ]; do
  case "$1" in
    --params-dir) params_dir=$(realpath "$2"); shift 2 ;;
    --rate) rate=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --bin-dir) bin_dir=$(realpath "$2"); shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --no-engage) engage=""; shift ;;
    --topics) topics=$2; shift 2 ;;
    --watch) watch=yes; shift ;;
    --shore-exec) shore_exec=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "run-scenario: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -f "$scenario" ] || { echo "run-scenario: no scenario file $scenario" >&2; exit 2; }
if [ -z "$bin_dir" ]; then
  bin_dir="$repo/target/release"
  . "$here/build-deps.sh"
  ensure_build_deps
  (cd "$repo" && cargo build --release --workspace --bins --locked)
fi
for b in vessel-sim vessel-bag shore-post; do
  [ -x "$bin_dir/$b" ] || { echo "run-scenario: no $bin_dir/$b (cargo build --release)" >&2; exit 1; }
done

rm -rf "$outdir"; mkdir -p "$outdir/logs"
outdir=$(realpath "$outdir")
# In the gap of the domain's own block of RTPS ports (7400 + 250·domain, of
# which discovery and user traffic take the first few dozen).
port=$(( 7600 + domain * 250 ))
export ROS_DISTRO=jazzy USV_DDS_INTERFACES=127.0.0.1 ROS_DOMAIN_ID=$domain
export here repo outdir params_dir rate duration bin_dir scenario engage port domain topics watch shore_exec

voyage() {
  local log="$outdir/logs"
  say() { echo "[run-scenario $(date -u +%H:%M:%S)] $*" | tee -a "$log/run-scenario.log" >&2; }
  USV_USE_SIM_TIME=1 "$here/run-vessel.sh" --params-dir "$params_dir" --log-dir "$log" \
    --bin-dir "$bin_dir" --domain "$domain" -- --input "udp://127.0.0.1:$port" &
  local vessel=$!
  local record_args=(--use-sim-time --output "$outdir/bag")
  for t in $topics; do record_args+=(--topic "$t"); done
  "$bin_dir/vessel-bag" record "${record_args[@]}" >"$log/vessel_bag.log" 2>&1 &
  local recorder=$!
  # Discovery before the first step, so the recorder and the nodes see the
  # voyage from its start (nodes ignore input until the first /clock anyway).
  sleep 2
  local sim_args=(--scenario "$scenario" --output "udp://127.0.0.1:$port" --rate "$rate")
  [ -n "$duration" ] && sim_args+=(--duration "$duration")
  # Real time until the shore post has engaged track control, then fast.
  [ -n "$engage" ] && sim_args+=(--real-time-until-track)
  "$bin_dir/vessel-sim" "${sim_args[@]}" >"$log/vessel_sim.log" 2>&1 &
  local sim=$!
  say "scenario $scenario at ${rate}x, graph on domain $domain, NMEA on udp port $port"
  local shore=0
  if [ -n "$engage" ]; then
    # Track control is refused until the plan is out and the position fresh
    # (MSC.74(69) approach checks): retried for 30 s.
    USV_USE_SIM_TIME=1 RUST_LOG=info,rustdds=off "$bin_dir/shore-post" --post-id "scenario shore post" \
      --exec "take; retry 30 mode track${shore_exec:+; $shore_exec}" --stay --plain 0 >"$log/shore_post.out" 2>"$log/shore_post.log" &
    shore=$!
    local engaged=""
    for _ in $(seq 1 600); do
      kill -0 $sim 2>/dev/null || break
      kill -0 $shore 2>/dev/null || break
      grep -q "ok: mode track" "$log/shore_post.out" 2>/dev/null && { engaged=yes; break; }
      sleep 0.1
    done
    if [ -n "$engaged" ]; then say "track control engaged"; else say "track control NOT engaged: $(cat "$log/shore_post.out")"; fi
  fi
  local watcher=0
  if [ -n "$watch" ]; then
    # The watch is a display: its own DDS chatter would only push the track off the screen.
    RUST_LOG=warn,rustdds=off "$bin_dir/usv-echo" &
    watcher=$!
  fi
  local rc=0
  wait $sim || rc=$?
  if [ $watcher -gt 0 ]; then kill -INT $watcher 2>/dev/null; wait $watcher 2>/dev/null || true; fi
  say "simulation ended (status $rc)"
  if [ $shore -gt 0 ]; then kill -TERM $shore 2>/dev/null; wait $shore 2>/dev/null || true; fi
  # What every process cost, before they are stopped.
  resources "$log/supervisor.log" $recorder >"$outdir/resources.json" || true
  kill -INT $recorder 2>/dev/null || true
  wait $recorder 2>/dev/null || true
  kill -TERM $vessel 2>/dev/null || true
  wait $vessel 2>/dev/null || true
  return $rc
}

# CPU time (user + system) and peak resident memory of every node, from
# /proc, as JSON: the nodes' pids from the supervisor's log.
resources() {
  local sup=$1 recorder=$2 tck first=1
  tck=$(getconf CLK_TCK)
  echo "{"
  while read -r node pid; do
    [ -r "/proc/$pid/stat" ] || continue
    local stat cpu hwm
    stat=$(sed 's/^.*) //' "/proc/$pid/stat")
    cpu=$(echo "$stat" | awk -v t="$tck" '{printf "%.2f", ($12 + $13) / t}')
    hwm=$(awk '/^VmHWM/ {print $2}' "/proc/$pid/status")
    [ $first = 1 ] || echo ","
    first=0
    printf '  "%s": {"cpu_s": %s, "peak_rss_kib": %s}' "$node" "$cpu" "${hwm:-0}"
  done < <(sed -n 's/.*started \([a-z_]*\) (pid \([0-9]*\)).*/\1 \2/p' "$sup"; echo "vessel_bag $recorder"; )
  echo ""
  echo "}"
}
export -f voyage resources

rc=0
if [ -n "${USV_NETNS:-}" ] || [ "$(id -u)" != 0 ]; then
  [ -n "${USV_NETNS:-}" ] || echo "!! not root: DDS restricted to 127.0.0.1 (no network namespace)" >&2
  bash -c voyage || rc=$?
else
  ns="usvscn$$"
  netns_up "$ns" || { echo "run-scenario: cannot create network namespace $ns" >&2; exit 1; }
  trap 'netns_down "$ns"' EXIT
  ip netns exec "$ns" bash -c voyage || rc=$?
fi

"$bin_dir/vessel-bag" summary "$outdir/bag" --out "$outdir/summary.json"
"$bin_dir/vessel-bag" plot "$outdir/bag" --out "$outdir/track.svg"
echo "== $outdir: bag/, summary.json, track.svg, resources.json, logs/"
exit $rc
