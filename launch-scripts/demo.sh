#!/usr/bin/env bash
# The main job on its built-in default: builds the stack, then runs the vessel
# graph (sensor bridge + CG reducer, separate processes on real DDS) inside a
# loopback-only network namespace, fed by a shipped recording of a real
# SkyTraq dual-antenna GNSS receiver (position and heading) (gpsd test data) replayed at its own pace, and prints
# the CG track live. Ctrl-C stops it cleanly.
#
#   launch-scripts/demo.sh [--duration SECONDS]
#
# Until the vessel simulator lands (issue "Simulated vessel ..."), the
# recording stands in for the ship.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
cd "$repo"
. "$here/netns.sh"

duration=""
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration=$2; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "demo: unknown argument $1" >&2; exit 2 ;;
  esac
done

echo "== building (release)"
cargo build --release --workspace --bins --locked

export ROS_DISTRO=jazzy USV_DDS_INTERFACES=127.0.0.1
log_dir="$repo/logs/demo"
rm -rf "$log_dir"; mkdir -p "$log_dir"
recording="$repo/tests/data/gpsd/daemon/skytraq-PX1172RH_DS.log"
bridge_args=(--input "file:$recording?pace=log&loop=true")

run() {
  "$here/run-vessel.sh" --params-dir "$here/params/default" --log-dir "$log_dir" \
    --bin-dir "$repo/target/release" --domain 42 -- "${bridge_args[@]}" &
  vessel=$!
  sleep 2
  echo "== CG of the ship (nav/cg), from $recording; logs in $log_dir"
  echo_args=()
  [ -n "$duration" ] && echo_args+=(--duration "$duration")
  # The monitor is a display: its own DDS chatter (and RustDDS's shutdown noise)
  # would only push the track off the screen; the nodes keep theirs in the logs.
  ROS_DOMAIN_ID=42 RUST_LOG=warn,rustdds=off "$repo/target/release/usv-echo" "${echo_args[@]}" || true
  kill -TERM $vessel 2>/dev/null || true
  wait $vessel 2>/dev/null || true
}

ns="usvdemo$$"
if [ "$(id -u)" = 0 ] && netns_up "$ns"; then
  trap 'netns_down "$ns"' EXIT
  echo "== network namespace $ns (only loopback): no DDS packet leaves this machine"
  export -f run; export here repo log_dir recording duration
  ip netns exec "$ns" bash -c "$(declare -p bridge_args); run"
else
  echo "!! cannot create a network namespace (not root?): DDS restricted to 127.0.0.1 instead" >&2
  run
fi
echo "== demo stopped; node logs: $log_dir"
