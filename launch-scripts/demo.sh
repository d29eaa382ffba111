#!/usr/bin/env bash
# The main job on its built-in default: builds the stack, then sails the
# simulated example container ship along the whole shipped demo route off
# Odesa (launch-scripts/params/default/routes/odesa-gulf.csv, 4 legs, 3 turns,
# about 1.5 h of voyage) in a 0.8 kn current and a 20 kn wind, through the
# whole vessel graph over real DDS — sensor bridge, CG reducer, planner,
# drift estimator, deviation alarm, track controller, vessel link, each its
# own process —
# on simulated time at 30 times real time, inside a loopback-only network
# namespace, with a recorder on every topic. The simulator (vessel-sim, test
# equipment) sends NMEA 0183 over UDP to the bridge as the ship's sensors
# would and obeys control/rudder_order; a shore post (shore-post) takes
# command through vessel-link and engages track control once the plan is
# out, and stays on the link. While it sails the watch is
# printed once a second; at the end a summary (XTE, alerts, time) and where
# the bag (rosbag2, MCAP) and the chart of the voyage (SVG) are.
#
#   launch-scripts/demo.sh [--duration SIMULATED_S] [--rate X]
#                          [--scenario FILE --params-dir DIR] [--out DIR]
#
# E.g. seed 001's Chornomorsk approach with the patrol vessel it fits:
#   launch-scripts/demo.sh --scenario tests/scenarios/chornomorsk.yaml \
#       --params-dir tests/scenarios/params/chornomorsk
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
cd "$repo"

scenario="$here/scenarios/odesa-gulf.yaml"
params_dir="$here/params/default"
out="$repo/logs/demo"
rate=30
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) extra+=(--duration "$2"); shift 2 ;;
    --rate) rate=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --params-dir) params_dir=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "demo: unknown argument $1" >&2; exit 2 ;;
  esac
done

. "$here/build-deps.sh"
ensure_build_deps
echo "== building (release)"
cargo build --release --workspace --bins --locked

echo "== sailing $scenario at ${rate}x real time (vessel graph parameters: $params_dir)"
rc=0
bash "$here/run-scenario.sh" "$scenario" "$out" --params-dir "$params_dir" --rate "$rate" \
  --bin-dir "$repo/target/release" --watch "${extra[@]}" || rc=$?

python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
s = json.load(open(f"{out}/summary.json"))
def m(v): return "-" if v is None else f"{v:.1f} m"
print()
print(f"== voyage: {s['duration_s'] / 60:.1f} min of simulated time from {s['start_utc']}, plan {s['plan']['plan_id']} rev {s['plan']['revision']}")
print(f"   XTE rms {m(s['xte_rms_m'])}, max {m(s['xte_max_m'])} (legs {m(s['xte_legs_max_m'])}, arcs {m(s['xte_arcs_max_m'])}); "
      f"largest displacement from the plan point (seed 001) {m(s['max_deviation_m'])}")
r = s["rudder"]
if r["max_abs_rad"] is not None:
    print(f"   rudder: {r['orders']} orders, largest {r['max_abs_rad'] * 57.29578:.1f}°, worked {r['sum_abs_change_rad'] * 57.29578:.0f}° in all")
print("   modes: " + "; ".join(f"{c['t_s']:.0f} s {c['mode']}/{c['position_source']}" + (f" ({c['reason']})" if c['reason'] else "") for c in s["modes"]))
print(f"   alerts ({len(s['alerts'])}):")
for a in s["alerts"]:
    until = "still active" if a["cleared_s"] is None else f"cleared {a['cleared_s']:.0f} s"
    print(f"     {a['raised_s']:7.0f} s  {a['priority']:<8} {a['kind']:<20} {until:<16} {a['text']}")
res = json.load(open(f"{out}/resources.json"))
print("   CPU time / peak memory per process: " + ", ".join(f"{k} {v['cpu_s']:.1f} s / {v['peak_rss_kib'] / 1024:.0f} MiB" for k, v in res.items()))
print(f"== bag: {out}/bag   chart: {out}/track.svg   summary: {out}/summary.json   logs: {out}/logs")
PY
exit $rc
