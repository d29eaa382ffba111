#!/usr/bin/env bash
# Starts the vessel node graph, supervises it, and stops it cleanly.
#
#   run-vessel.sh [--params-dir DIR] [--namespace NS] [--domain ID]
#                 [--log-dir DIR] [--bin-dir DIR] [--nodes "a b"]
#                 [--dds-interface ADDR] [--keystore DIR]
#                 [-- EXTRA SENSOR-BRIDGE ARGS]
#
# --keystore DIR runs every node with DDS Security (ROS_SECURITY_ENABLE=true,
# ROS_SECURITY_KEYSTORE=DIR, strategy Enforce; each node's enclave is
# /<namespace>/<node>, made by make-keystore.sh); without it the nodes run
# unsecured and say so on /diagnostics.
#
# Each node gets <params-dir>/<node>.yaml when it exists (ROS 2 parameter
# file), writes its log to <log-dir>/<node>.log, and is restarted with
# back-off (1 s doubling to 30 s; reset after a minute of good running) when it
# exits; every exit and restart is reported here and in <log-dir>/supervisor.log.
# SIGINT/SIGTERM stop all nodes with SIGTERM (so DDS peers are told), then
# SIGKILL whatever is still alive after 4 s.
set -u

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)

params_dir="$here/params/default"
namespace=/usv
domain=${ROS_DOMAIN_ID:-0}
log_dir="$repo/logs/vessel"
bin_dir="$repo/target/release"
nodes="sensor_bridge cg_reducer planner drift_estimator deviation_alarm track_controller vessel_link traffic_monitor safety_monitor"
dds_interfaces=${USV_DDS_INTERFACES:-}
bridge_extra=()
keystore=""

while [ $# -gt 0 ]; do
  case "$1" in
    --params-dir) params_dir=$2; shift 2 ;;
    --namespace) namespace=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --log-dir) log_dir=$2; shift 2 ;;
    --bin-dir) bin_dir=$2; shift 2 ;;
    --nodes) nodes=$2; shift 2 ;;
    --dds-interface) dds_interfaces=${dds_interfaces:+$dds_interfaces,}$2; shift 2 ;;
    --keystore) keystore=$2; shift 2 ;;
    --) shift; bridge_extra=("$@"); break ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "run-vessel: unknown argument $1" >&2; exit 2 ;;
  esac
done

mkdir -p "$log_dir"
export ROS_DOMAIN_ID=$domain
export USV_NAMESPACE=$namespace
[ -n "$dds_interfaces" ] && export USV_DDS_INTERFACES=$dds_interfaces
export ROS_DISTRO=${ROS_DISTRO:-jazzy}
if [ -n "$keystore" ]; then
  [ -d "$keystore/enclaves" ] || { echo "run-vessel: --keystore $keystore: no enclaves/ (make-keystore.sh makes it)" >&2; exit 2; }
  export ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE=$(cd "$keystore" && pwd) ROS_SECURITY_STRATEGY=Enforce
fi

say() { echo "[run-vessel $(date -u +%H:%M:%S)] $*" | tee -a "$log_dir/supervisor.log" >&2; }

for node in $nodes; do
  bin="$bin_dir/${node//_/-}"
  [ -x "$bin" ] || { say "no binary $bin for node $node (build with: cargo build --release)"; exit 1; }
done

supervise() {
  local node=$1 bin="$bin_dir/${1//_/-}" backoff=1 child=0 started rc
  local args=()
  [ -f "$params_dir/$node.yaml" ] && args+=(--params-file "$params_dir/$node.yaml")
  [ "$node" = sensor_bridge ] && args+=("${bridge_extra[@]}")
  local stopping=0
  trap 'stopping=1; [ $child -gt 0 ] && kill -TERM $child 2>/dev/null' TERM INT
  while [ $stopping -eq 0 ]; do
    started=$(date +%s)
    "$bin" "${args[@]}" >>"$log_dir/$node.log" 2>&1 &
    child=$!
    # A TERM between the fork and the line above found no child to pass on to.
    [ $stopping -eq 1 ] && kill -TERM $child 2>/dev/null
    say "started $node (pid $child)"
    wait $child; rc=$?
    if [ $stopping -eq 1 ]; then
      # wait returns as soon as the trapped signal arrives; give the node 4 s
      # to leave DDS cleanly before it is killed.
      for _ in $(seq 40); do kill -0 $child 2>/dev/null || break; sleep 0.1; done
      kill -KILL $child 2>/dev/null && say "$node did not stop within 4 s: killed"
      break
    fi
    if [ $(( $(date +%s) - started )) -ge 60 ]; then backoff=1; fi
    say "$node exited with status $rc; restarting in ${backoff}s (log: $log_dir/$node.log)"
    # The back-off sleep is the child now, so a TERM during it ends it too.
    sleep $backoff & child=$!
    wait $child
    backoff=$(( backoff * 2 > 30 ? 30 : backoff * 2 ))
  done
  say "stopped $node"
}

stop_all() {
  say "stopping the vessel graph"
  # Every supervisor forked so far, including one whose pid the loop below
  # had not yet recorded when the signal came.
  local sups
  sups=$(jobs -p)
  [ -n "$sups" ] && kill -TERM $sups 2>/dev/null
  local deadline=$(( $(date +%s) + 6 ))
  while [ $(date +%s) -lt $deadline ]; do
    alive=0
    for p in $sups; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.2
  done
  [ -n "$sups" ] && kill -KILL $sups 2>/dev/null
  wait 2>/dev/null
  say "vessel graph stopped"
  exit 0
}
# Installed before any supervisor exists: a TERM during start-up must not
# leave supervisors behind that restart nodes forever.
trap stop_all TERM INT
for node in $nodes; do
  supervise "$node" &
done
say "vessel graph up: nodes [$nodes], namespace $namespace, domain $domain, logs in $log_dir"

wait
