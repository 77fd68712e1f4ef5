#!/usr/bin/env bash
# Lahar's test suite: installs what the tests need (VTK's reader and meshio read our VTU files
# back; NVRTC and the CUDA headers, from NVIDIA's wheels, compile every CUDA kernel without a
# GPU), then runs every test in release mode.
set -euo pipefail
cd "$(dirname "$0")/.."
# System packages (as root, when missing): DejaVu Sans for the text of the validation figures,
# Mesa's lavapipe, the software Vulkan device the GPU tests run on without a GPU.
if [ "$(id -u)" = 0 ] && { [ ! -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || ! ls /usr/share/vulkan/icd.d/lvp_icd* >/dev/null 2>&1; }; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update
    apt-get install -y --no-install-recommends fonts-dejavu-core mesa-vulkan-drivers libvulkan1
fi
python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore \
    meshio==5.3.5 vtk==9.7.2
if [ ! -e target/nvrtc/nvidia/cuda_nvrtc/lib/libnvrtc.so.12 ]; then
    python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore \
        --target target/nvrtc nvidia-cuda-nvrtc-cu12==12.9.86 nvidia-cuda-runtime-cu12==12.9.79
fi
# lavapipe wants a runtime directory.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
cargo test --release --workspace "$@"
