#!/usr/bin/env bash
# Runs the showcase scenarios with the Release CLI and prints where their
# outputs are: the four chapter-8 experiments with the velocity potential
# (pictures, snapshots, plots, an interactive replay, an animated GIF and,
# where ffmpeg is installed, a video), and the concave one again with the
# APF baseline, which stays trapped; then chapter-9 formations: a V of five
# that narrows through a passage, one that falls into single file at a
# very narrow one, and three X80s at their real scale.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=./build/bin/formation
for s in no-obstacles one-obstacle concave narrow-passage; do
  "$cli" run "thesis/ch8-$s" --out "out/thesis/ch8-$s" --snapshots 10 --plots --replay --gif --video
done
"$cli" run thesis/ch8-concave --set controller.type=apf --out out/thesis/ch8-concave-apf --plots --replay 2>/dev/null
for s in v-narrow-passage v-very-narrow-passage v-circle x80-v-narrow-passage; do
  "$cli" run "thesis/ch9-$s" --out "out/thesis/ch9-$s" --snapshots 5 --plots --replay --gif
done
echo
echo "Open out/thesis/*/replay.html in a browser; pictures are out/thesis/*/final.png"
