#!/usr/bin/env bash
# Lahar's test suite: installs what the tests need (meshio reads our VTU files back), then
# runs every test in release mode.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore meshio
# The GPU tests run on a Vulkan device; without a GPU that is Mesa's lavapipe
# (apt-get install mesa-vulkan-drivers libvulkan1), which wants a runtime directory.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
cargo test --release --workspace "$@"
