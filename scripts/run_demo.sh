#!/usr/bin/env bash
# Installs dependencies, builds sliver (Release) and runs the main job on its built-in default:
# certify the motor test rig of paper 000 under state feedback for every alpha in [-1.5, 4.5] and
# beta in [30, 90], then pave the gains (k1, k2) into the guaranteed-stable set (picture in demo-out/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target sliver
echo "== sliver verify builtin:motor-rig"
status=0
build/app/sliver verify builtin:motor-rig || status=$?
echo "== sliver pave builtin:motor-rig-gains --over k1,k2 --out demo-out"
build/app/sliver pave builtin:motor-rig-gains --over k1,k2 --min-width 0.1 --out demo-out
exit "$status"
