#!/usr/bin/env bash
# Runs the benchmarks in release mode inside a loopback-only network namespace.
#   launch-scripts/bench.sh [USV_BENCH_SAMPLES=N in the environment]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
cd "$repo"
. "$here/netns.sh"
cargo build --release --workspace --bins
export USV_BIN_DIR="${CARGO_TARGET_DIR:-$repo/target}/release" ROS_DISTRO=jazzy USV_DDS_INTERFACES=127.0.0.1
ns="usvbench$$"
if [ "$(id -u)" = 0 ] && netns_up "$ns"; then
  trap 'netns_down "$ns"' EXIT
  export USV_NETNS=$ns
  ip netns exec "$ns" env "PATH=$PATH" cargo bench -p usv-nav-tests "$@"
else
  echo "!! no network namespace: benchmark runs with participants restricted to 127.0.0.1" >&2
  cargo bench -p usv-nav-tests "$@"
fi
