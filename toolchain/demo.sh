#!/usr/bin/env bash
# The main job, from a fresh clone on a fresh Debian 12 machine (as root).
set -euo pipefail
cd "$(dirname "$0")/.."
toolchain/bootstrap-deps.sh core >&2
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j "$(nproc)" --target spinhold >&2
exec build/host-release/sim/spinhold massprops sim/scenarios/reference.toml "$@"
