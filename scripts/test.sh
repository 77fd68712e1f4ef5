#!/usr/bin/env bash
# Lahar's test suite: installs what the tests need (meshio reads our VTU files back), then
# runs every test in release mode.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore meshio
cargo test --release --workspace "$@"
