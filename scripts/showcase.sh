#!/usr/bin/env bash
# Runs the showcase scenarios with the Release CLI and prints where their
# outputs are: the four chapter-8 experiments with the velocity potential,
# and the concave one again with the APF baseline, which stays trapped.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=./build/bin/formation
for s in no-obstacles one-obstacle concave narrow-passage; do
  "$cli" run "thesis/ch8-$s" --out "out/thesis/ch8-$s"
done
"$cli" run thesis/ch8-concave --set controller.type=apf --out out/thesis/ch8-concave-apf 2>/dev/null
echo
echo "Pictures: out/thesis/*/final.png"
