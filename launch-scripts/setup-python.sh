#!/usr/bin/env bash
# Creates (or refreshes) the Python venv of the test checkers at $REPO/.venv with
# the pinned packages of tests/py/requirements.txt: rosbags, cyclonedds, mcap,
# mcap-ros2-support. They are independent implementations used only by tests
# (CDR bytes, DDS interop, bags); the stack itself has no Python.
#
# Idempotent and fast when already set up: pip runs only when the stamp file
# .venv/.requirements.stamp does not match the requirements (and Python) it was
# made for. Prints the venv's python path on its last line.
#
# Env: PYTHON (interpreter to create the venv with, default python3).
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$REPO/.venv"
REQ="$REPO/tests/py/requirements.txt"
STAMP="$VENV/.requirements.stamp"
PY_BOOT="${PYTHON:-python3}"

log() { echo "setup-python: $*" >&2; }

if ! command -v "$PY_BOOT" >/dev/null 2>&1; then
    log "no '$PY_BOOT' on PATH (set PYTHON=/path/to/python3.10+)"
    exit 1
fi

# What the stamp records: the requirements' content and the base interpreter.
want_stamp() {
    {
        sha256sum "$REQ" | cut -d' ' -f1
        "$VENV/bin/python" -c 'import sys; print(sys.version.split()[0], sys.base_prefix)'
    }
}

# A venv whose python no longer runs (interpreter moved or removed) is rebuilt.
if [ -d "$VENV" ] && ! "$VENV/bin/python" -c 'import sys' >/dev/null 2>&1; then
    log "$VENV is broken; recreating"
    rm -rf "$VENV"
fi

if [ ! -x "$VENV/bin/python" ]; then
    log "creating $VENV with $("$PY_BOOT" --version 2>&1)"
    "$PY_BOOT" -m venv "$VENV"
fi

if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$(want_stamp)" ]; then
    log "up to date ($STAMP)"
else
    log "installing $(grep -cvE '^\s*(#|$)' "$REQ") pinned packages from $REQ"
    rm -f "$STAMP"
    "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r "$REQ"
    # Fail here, not in a test, when a package installed but does not import
    # (e.g. a cyclonedds wheel without its bundled C library).
    "$VENV/bin/python" - <<'PY'
import importlib
for mod in ("rosbags.typesys", "rosbags.serde", "cyclonedds.domain", "cyclonedds.idl",
            "mcap.reader", "mcap_ros2.decoder"):
    importlib.import_module(mod)
PY
    want_stamp >"$STAMP"
    log "installed"
fi

echo "$VENV/bin/python"
