#!/usr/bin/env bash
# Runs the built tests of the workspace as a few concurrent `cargo test`
# groups instead of one: most end-to-end tests wait on DDS discovery, node
# start-up and real-time timeouts rather than on the CPU, and `cargo test`
# runs its test binaries one after another: one group kept a 2-core machine
# about half busy for 14 minutes (measured: the scenario suite one core, the
# other end-to-end tests a third of one). Called by launch-scripts/test-all.sh
# (inside its network namespace) after the builds.
#
#   launch-scripts/run-tests.sh [extra cargo test args]
#
# With extra arguments (a filter, `--test NAME`, ...) it is a plain
# `cargo test --workspace --locked ARGS`, one group, as before.
#
# The groups: the closed-loop scenario suite (release binaries), alone; then
# together the CPU-heavy end-to-end tests, the other end-to-end tests of
# usv-nav-tests (every other tests/*.rs) at a lower priority, and every other
# package's tests with the support library's at the lowest. DDS domains
# are claimed across processes (tests/support/lib.rs unique_domain), so the
# groups' participants never meet.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
cd "$repo"

if [ $# -gt 0 ]; then
  exec cargo test --workspace --locked "$@"
fi

logs=$(mktemp -d "${TMPDIR:-/tmp}/usv-tests.XXXXXX")
trap 'rm -rf "$logs"' EXIT
groups=(scenarios heavy-end-to-end end-to-end packages)
run_group() {
  local name=$1
  shift
  local start=$SECONDS
  "$@" >"$logs/$name.log" 2>&1
  echo $? >"$logs/$name.rc"
  echo "-- group $name: exit $(cat "$logs/$name.rc") after $((SECONDS - start)) s"
}
# The end-to-end tests that sail on simulated time at 10 times real time or
# keep a secured graph busy (most of their seconds are CPU).
heavy=(replay voyage security cyclone_security)
light=()
for f in tests/*.rs; do
  n=$(basename "$f" .rs)
  case " scenarios ${heavy[*]} " in *" $n "*) ;; *) light+=(--test "$n") ;; esac
done
heavy_args=()
for n in "${heavy[@]}"; do [ -f "tests/$n.rs" ] && heavy_args+=(--test "$n"); done
# First the scenario suite alone: it sails at 15 times real time, where the
# track controller's 2 s heading timeout is 0.13 s of real time; beside the
# other test groups it lost the heading or the log in each of four runs.
echo "-- test group scenarios (alone)"
run_group scenarios cargo test --locked --no-fail-fast -p usv-nav-tests --test scenarios
# Then the rest at once: the heavy end-to-end tests first in line for the CPU,
# the light ones (mostly waiting on discovery and timeouts of seconds: a third
# of a core together) next, the package tests (CPU-bound, not timed) last.
echo "-- test groups at once: heavy end-to-end (${heavy_args[*]}); end-to-end (${light[*]}); packages"
run_group heavy-end-to-end cargo test --locked --no-fail-fast -p usv-nav-tests "${heavy_args[@]}" &
run_group end-to-end nice -n 5 cargo test --locked --no-fail-fast -p usv-nav-tests "${light[@]}" &
run_group packages nice -n 19 bash -c 'cargo test --locked --no-fail-fast --workspace --exclude usv-nav-tests &&
  cargo test --locked --no-fail-fast -p usv-nav-tests --lib && cargo test --locked --no-fail-fast -p usv-nav-tests --doc' &
wait

failed=()
for g in "${groups[@]}"; do
  echo
  echo "==== test group $g (exit $(cat "$logs/$g.rc"))"
  cat "$logs/$g.log"
  [ "$(cat "$logs/$g.rc")" = 0 ] || failed+=("$g")
done
echo
if [ ${#failed[@]} -gt 0 ]; then
  echo "!! test groups failed: ${failed[*]}" >&2
  exit 1
fi
echo "== all test groups passed"
