#!/usr/bin/env bash
# Re-creates the committed bags of tests/data/bags/ (replayed by tests/replay.rs):
# each one a closed-loop scenario of tests/scenarios/ sailed by
# launch-scripts/run-scenario.sh (vessel-sim on /clock → NMEA → the whole
# vessel graph → rudder orders back, every node on simulated time), recorded
# on the graph's typed inputs and the outputs the replay test compares.
#
#   tests/data/bags/make.sh [NAME ...]      (default: every bag below)
#
# Run it as root (run-scenario.sh makes its own network namespace) or inside
# one (USV_NETNS). Uses the release binaries of target/release (built here),
# or $USV_RELEASE_BIN_DIR; the Python of the test venv ($USV_PYTHON, default
# .venv/bin/python: launch-scripts/setup-python.sh) for zstd_chunks.py.
#
# For each bag NAME it writes tests/data/bags/NAME/:
#   bag/           the rosbag2 directory (metadata.yaml, bag_0.mcap) as
#                  vessel-bag record wrote it, its chunks then zstd-compressed
#                  by zstd_chunks.py (messages, times and QoS unchanged)
#   summary.json   vessel-bag summary of the recording (for a reader; the test
#                  compares with the bag itself)
#   README.md      how it was made: command, commit, scenario, parameters
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../../.." && pwd)

# name | scenario | simulated seconds | what it covers
bags=(
  "gnss-dropout-360s|gnss-dropout|360|No GNSS from 200 s to 260 s in a 0.5 kn cross current: position_lost and dead_reckoning alerts, the controller on dead reckoning and back on GNSS, the recovery after it"
  "current-step-300s|current-step|300|Calm water, then at 150 s a 1 kn current across the first leg at once: the drift estimate converging, the XTE peak and the recovery"
)
params_rel=tests/scenarios/params/sea-trial
topics="sensors/gnss/fix sensors/gnss/velocity sensors/heading sensors/water_speed sensors/wind sensors/rudder sensors/health control/command nav/cg nav/drift plan/trajectory control/status control/rudder_order control/heading_order alarms/state alarms/deviation"
# 10, not faster: the recording must be of a graph that kept up.
rate=10
domain=${ROS_DOMAIN_ID:-77}
python=${USV_PYTHON:-$repo/.venv/bin/python}

wanted=("$@")
cd "$repo"
if [ -n "${USV_RELEASE_BIN_DIR:-}" ]; then
  bin_dir=$(realpath "$USV_RELEASE_BIN_DIR")
else
  cargo build --release --workspace --bins
  bin_dir=$repo/target/release
fi
[ -x "$python" ] || { echo "make.sh: no Python $python (launch-scripts/setup-python.sh)" >&2; exit 1; }
commit=$(git rev-parse HEAD)
dirty=$(git status --short -- msgs nodes launch-scripts tests/scenarios Cargo.toml Cargo.lock || true)

for entry in "${bags[@]}"; do
  IFS='|' read -r name scenario duration covers <<<"$entry"
  if [ ${#wanted[@]} -gt 0 ] && [[ ! " ${wanted[*]} " == *" $name "* ]]; then continue; fi
  tmp=$(mktemp -d)
  # The command as a reader would type it from the repository root.
  cmd=(bash launch-scripts/run-scenario.sh "tests/scenarios/$scenario.yaml" "$tmp/out"
       --params-dir "$params_rel" --bin-dir "$bin_dir" --rate "$rate" --duration "$duration"
       --domain "$domain" --topics "$topics")
  echo "== $name: ${cmd[*]}"
  "${cmd[@]}"
  out=$here/$name
  rm -rf "$out"; mkdir -p "$out/bag"
  cp "$tmp/out/bag/metadata.yaml" "$out/bag/"
  "$python" "$here/zstd_chunks.py" "$tmp/out/bag/bag_0.mcap" "$out/bag/bag_0.mcap"
  cp "$tmp/out/summary.json" "$out/summary.json"
  size=$(du -k "$out/bag" | cut -f1)
  {
    echo "# $name"
    echo
    echo "$covers."
    echo
    echo "Scenario \`tests/scenarios/$scenario.yaml\`, cut at $duration simulated seconds;"
    echo "vessel graph parameters \`$params_rel/\` (the planner plans"
    echo "\`tests/scenarios/routes/sea-trial.csv\` for the example 2 100 TEU container ship"
    echo "at 10 m draught, plan id \`sea-trial\`). Sailed at ${rate}× real time on simulated"
    echo "time, track control engaged from \"shore\" by run-scenario.sh (shore-post through vessel-link; the bag has what vessel-link passed on, control/command)."
    echo
    echo "Made by \`tests/data/bags/make.sh $name\` on $(date -u +%Y-%m-%d), which ran"
    echo "(release binaries; the bin dir given as \`target/release\`):"
    echo
    echo '    bash launch-scripts/run-scenario.sh tests/scenarios/'"$scenario"'.yaml OUT \'
    echo "      --params-dir $params_rel --bin-dir target/release \\"
    echo "      --rate $rate --duration $duration --domain $domain \\"
    echo "      --topics \"$topics\""
    echo
    echo "and then \`zstd_chunks.py OUT/bag/bag_0.mcap bag/bag_0.mcap\` (the same messages"
    echo "in zstd-compressed chunks) and copied \`OUT/bag/metadata.yaml\` and \`OUT/summary.json\`."
    echo
    echo "Commit: \`$commit\`"
    if [ -n "$dirty" ]; then
      echo "with these uncommitted changes in the working tree:"
      echo
      echo '```'
      echo "$dirty"
      echo '```'
    else
      echo "(clean working tree)."
    fi
    echo
    echo "Size: ${size} KiB (\`du -k bag\`)."
    echo
    echo '```'
    "$bin_dir/vessel-bag" info "$out/bag" | sed "s#$out/##"
    echo '```'
    echo
    echo "Replayed by \`tests/replay.rs\`: the recorded sensor inputs and control/command"
    echo "through cg_reducer, drift_estimator, planner, track_controller and"
    echo "deviation_alarm on the bag's /clock, outputs compared with the recorded ones."
    echo "Made by this project; licence as the repository (Apache-2.0)."
  } >"$out/README.md"
  rm -rf "$tmp"
  echo "== $out: ${size} KiB"
done
