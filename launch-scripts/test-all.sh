#!/usr/bin/env bash
# Sets up and runs every test of the stack: unit and table tests, recorded-log
# tests, property tests, CDR checks against rosbags, and the end-to-end tests
# that start the nodes as separate processes on real DDS (also against Cyclone
# DDS). Everything that talks DDS runs inside a network namespace of its own
# with only loopback, so no packet leaves this machine.
#
#   launch-scripts/test-all.sh [extra cargo test args]
#
# The tests run as concurrent groups (launch-scripts/run-tests.sh); extra
# arguments make it one plain `cargo test --workspace` with them.
#
# Needs root for the namespace (as on CI). Without it, it says so and runs the
# DDS tests with participants restricted to 127.0.0.1 instead.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
cd "$repo"
. "$here/netns.sh"

echo "== setup: system packages"
need=()
command -v ip >/dev/null || need+=(iproute2)
command -v tcpdump >/dev/null || need+=(tcpdump)
# OpenSSL for DDS Security (ros2-client's `security` feature links it); openssl
# itself makes the test keystores (launch-scripts/make-keystore.sh).
{ command -v pkg-config >/dev/null && pkg-config --exists openssl; } || need+=(libssl-dev pkg-config)
command -v openssl >/dev/null || need+=(openssl)
# Eclipse Cyclone DDS with its DDS Security plugins, headers and idlc: the
# independent implementation tests/cyclone_security.rs builds a subscriber
# against (Debian's 0.10.2; the PyPI wheel has no security plugins).
# Optional: where they cannot be had, that test says it is skipped and why.
cyclone=()
ls /usr/lib/*/libddsc0debian/libdds_security_auth.so >/dev/null 2>&1 || cyclone+=(libddsc0debian)
[ -f /usr/include/dds/dds.h ] || cyclone+=(cyclonedds-dev)
command -v idlc >/dev/null || cyclone+=(cyclonedds-tools)
if [ ${#need[@]} -gt 0 ] || [ ${#cyclone[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    apt-get update -qq
    [ ${#need[@]} -eq 0 ] || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
    [ ${#cyclone[@]} -eq 0 ] || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${cyclone[@]}" >/dev/null \
      || echo "!! could not install ${cyclone[*]}: tests/cyclone_security.rs will be skipped" >&2
  else
    echo "missing ${need[*]} ${cyclone[*]} and not root (or no apt-get): install them" >&2
  fi
fi

echo "== setup: Python checkers (rosbags, cyclonedds) in .venv"
bash "$here/setup-python.sh"
export USV_PYTHON="$repo/.venv/bin/python"

echo "== lint: rustfmt, clippy (warnings are errors)"
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings

echo "== build (debug, all targets)"
cargo build --workspace --all-targets --locked
# The closed-loop scenario suite (tests/scenarios.rs) sails on simulated time
# at 25x real time: the binaries as they are deployed, optimised.
echo "== build (release binaries, for the scenario suite)"
cargo build --release --workspace --bins --locked

export ROS_DISTRO=jazzy
export USV_BIN_DIR="${CARGO_TARGET_DIR:-$repo/target}/debug"
export USV_RELEASE_BIN_DIR="${CARGO_TARGET_DIR:-$repo/target}/release"
# Belt and braces inside the namespace; the only protection outside it.
export USV_DDS_INTERFACES=127.0.0.1
ns="usvtest$$"
if [ "$(id -u)" = 0 ] && netns_up "$ns"; then
  trap 'netns_down "$ns"' EXIT
  foreign=$(netns_foreign_links "$ns")
  [ -z "$foreign" ] || { echo "namespace $ns has links besides lo: $foreign" >&2; exit 1; }
  echo "== tests (inside network namespace $ns: only lo, multicast on)"
  export USV_NETNS="$ns"
  ip netns exec "$ns" env "PATH=$PATH" bash "$here/run-tests.sh" "$@"
else
  echo "!! cannot create a network namespace here: DDS tests run on the host with participants restricted to 127.0.0.1" >&2
  bash "$here/run-tests.sh" "$@"
fi
