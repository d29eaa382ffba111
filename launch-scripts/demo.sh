#!/usr/bin/env bash
# The main job on its built-in default: builds the stack, then sails the
# simulated example container ship on the shipped demo route off Odesa, with
# current and wind, through the whole vessel graph over real DDS (sensor
# bridge, CG reducer, planner, drift estimator, deviation alarm, track
# controller — separate processes) inside a loopback-only network namespace.
# The simulator (vessel-sim, test equipment) sends NMEA 0183 over UDP to the
# bridge as the ship's sensors would and obeys control/rudder_order; the demo
# engages track control from "shore" (usv-command) once the plan is out and
# prints the watch once a second, then a summary. Ctrl-C stops it cleanly.
#
#   launch-scripts/demo.sh [--duration SECONDS] [--scenario FILE]
#
# The voyage runs in real time: the default scenario sails the first leg and
# turn of the route in its 30 min; --duration 300 gives a five-minute look.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
cd "$repo"
. "$here/netns.sh"

duration=""
scenario="$here/scenarios/odesa-gulf.yaml"
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "demo: unknown argument $1" >&2; exit 2 ;;
  esac
done

echo "== building (release)"
cargo build --release --workspace --bins --locked

export ROS_DISTRO=jazzy USV_DDS_INTERFACES=127.0.0.1
log_dir="$repo/logs/demo"
rm -rf "$log_dir"; mkdir -p "$log_dir"
port=10110
bridge_args=(--input "udp://127.0.0.1:$port")

run() {
  bin="$repo/target/release"
  "$here/run-vessel.sh" --params-dir "$here/params/default" --log-dir "$log_dir" \
    --bin-dir "$bin" --domain 42 -- "${bridge_args[@]}" &
  vessel=$!
  ROS_DOMAIN_ID=42 "$bin/vessel-sim" --scenario "$scenario" --output "udp://127.0.0.1:$port" \
    >"$log_dir/vessel_sim.log" 2>&1 &
  sim=$!
  echo "== simulated ship: $scenario (log $log_dir/vessel_sim.log)"
  # Track control is refused until the plan is out and the position fresh
  # (MSC.74(69) approach checks): ask again until it is accepted.
  engaged=""
  for _ in $(seq 1 20); do
    if ROS_DOMAIN_ID=42 RUST_LOG=error,rustdds=off "$bin/usv-command" --post "demo shore post" --timeout 10 track; then
      engaged=yes; break
    fi
    sleep 2
  done
  [ -n "$engaged" ] || echo "!! track control not engaged; watching anyway" >&2
  echo_args=()
  [ -n "$duration" ] && echo_args+=(--duration "$duration")
  # The monitor is a display: its own DDS chatter (and RustDDS's shutdown noise)
  # would only push the track off the screen; the nodes keep theirs in the logs.
  ROS_DOMAIN_ID=42 RUST_LOG=warn,rustdds=off "$bin/usv-echo" "${echo_args[@]}" || true
  kill -TERM $sim 2>/dev/null || true
  kill -TERM $vessel 2>/dev/null || true
  wait $sim 2>/dev/null || true
  wait $vessel 2>/dev/null || true
}

ns="usvdemo$$"
if [ "$(id -u)" = 0 ] && netns_up "$ns"; then
  trap 'netns_down "$ns"' EXIT
  echo "== network namespace $ns (only loopback): no DDS packet leaves this machine"
  export -f run; export here repo log_dir duration scenario port
  ip netns exec "$ns" bash -c "$(declare -p bridge_args); run"
else
  echo "!! cannot create a network namespace (not root?): DDS restricted to 127.0.0.1 instead" >&2
  run
fi
echo "== demo stopped; node logs: $log_dir"
