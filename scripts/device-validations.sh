#!/usr/bin/env bash
# The long validations on an NVIDIA GPU, for a session lent one (each takes hours on the
# 2-core development machine): the narrow 3-D Bingham Poiseuille flow at 16 and 32 particles
# per metre, and SPHERIC Test 2 at dp 0.01713.
#
#   scripts/device-validations.sh [BINARY] [SPHERIC_REFERENCE_DIR] [OUT_DIR]
#
# BINARY defaults to device/lahar (scripts/device-check.sh --prepare makes it); the reference
# directory holds spheric_test2_marin_exp.csv (it is not in this repository: copy it into an
# ignored folder that travels with the working tree). Reports and figures go to OUT_DIR
# (default runs/device).
set -u
cd "$(dirname "$0")/.."
BIN=${1:-device/lahar}
REF=${2:-../shared/validation/spheric_test2}
OUT=${3:-runs/device}
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
if ! ldconfig -p | grep -qi nvrtc; then
    lib=$(find /usr/local /opt /usr/lib -name 'libnvrtc.so*' 2>/dev/null | head -n 1)
    [ -n "$lib" ] && export LD_LIBRARY_PATH="$(dirname "$lib")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
mkdir -p "$OUT"
timeout 240 "$BIN" validate poiseuille_bingham --dim 3 --ppm 16,32 --backend cuda \
    --out "$OUT/poiseuille_bingham_narrow" 2>&1 | grep -v '^\s*t = ' | tee "$OUT/poiseuille_bingham_narrow.txt"
timeout 300 "$BIN" validate spheric_test2 --dp 0.01713 --backend cuda --reference "$REF" \
    --out "$OUT/spheric_test2_dp0.01713" 2>&1 | grep -v '^\s*t = ' | tee "$OUT/spheric_test2_dp0.01713.txt"
