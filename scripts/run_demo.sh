#!/usr/bin/env bash
# Installs dependencies, builds sliver (Release) and runs the main job on its built-in defaults:
#  1. certify the motor test rig of paper 000 under state feedback for every alpha in [-1.5, 4.5] and
#     beta in [30, 90];
#  2. pave the gains (k1, k2) into the guaranteed-stable set (picture: demo-out/pave.png);
#  3. tune the gains for the least input amplitude with every candidate re-checked by the verifier;
#  4. reproduce the headline experiments of papers 000 and 004 (tables on stdout, plots in demo-out/),
#     then list the certificate verdicts of the paper-000 loops (the ISMC loop proved on its region).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target sliver
echo "== sliver verify builtin:motor-rig"
build/app/sliver verify builtin:motor-rig --quiet
echo "== sliver pave builtin:motor-rig-gains --over k1,k2 --min-width 0.1 --out demo-out/pave"
build/app/sliver pave builtin:motor-rig-gains --over k1,k2 --min-width 0.1 --out demo-out/pave --quiet
echo "== sliver tune builtin:motor-rig-input --out demo-out/tune.json"
build/app/sliver tune builtin:motor-rig-input --out demo-out/tune.json --quiet
mkdir -p demo-out
for experiment in ismc-motor ismo-motor adaptive-pneumatic; do
  echo "== sliver reproduce $experiment --out demo-out/$experiment"
  build/app/sliver reproduce "$experiment" --out "demo-out/$experiment" --quiet | tee "demo-out/$experiment.md"
done
# The verifier's verdicts on the simulated loops (quantity and sliver columns of the certificate rows).
echo "== certificates of the paper-000 loops (ISMC, state feedback, ISMO)"
grep -h '^| certificate:' demo-out/ismc-motor.md demo-out/ismo-motor.md | awk -F' [|] ' '{ print $1 " |" " " $3 }' | cut -c3-
