#!/usr/bin/env bash
# The main job, from a fresh clone on a fresh Debian 12 machine (as root): installs the
# Debian packages it needs, builds the `spinhold` command line and prints the mass-property
# history of the reference scenario as a table (docs/scenario.md). Extra arguments go to
# `spinhold massprops`, e.g. `--format csv` or `--dt 1`. Build output goes to stderr.
set -euo pipefail
cd "$(dirname "$0")/.."
toolchain/bootstrap-deps.sh core >&2
cmake --preset host-release >/dev/null  # errors still reach stderr
cmake --build --preset host-release -j "$(nproc)" --target spinhold >&2
exec build/host-release/sim/spinhold massprops sim/scenarios/reference.toml "$@"
