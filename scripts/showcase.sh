#!/usr/bin/env bash
# Runs the showcase scenarios with the Release CLI and prints where their
# outputs are: the four chapter-8 experiments with the velocity potential
# (pictures, snapshots, plots, an interactive replay, an animated GIF and,
# where ffmpeg is installed, a video), and the concave one again with the
# APF baseline, which stays trapped; then chapter-9 formations: a V of five
# that narrows through a passage, one that falls into single file at a
# very narrow one, and three X80s at their real scale; then chapter-10
# swarms: the thesis' twenty robots, an antipodal swap through the middle,
# the swarm round a concave obstacle, 2000 robots generated into a cave
# (formation new) run on two threads, and a short benchmark; and a platoon
# of three X80s driven in real time through the X80 protocol, against the
# emulator standing in for the robots (docs/hardware.md).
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
for s in swarm-20 circle-swap-20 swarm-concave; do
  "$cli" run "thesis/ch10-$s" --out "out/thesis/ch10-$s" --snapshots 20 --plots --replay --gif
done
mkdir -p out/swarm
"$cli" new --robots 2000 --world cave --seed 1 --out out/swarm/cave-2000.yaml
"$cli" run out/swarm/cave-2000.yaml --out out/swarm/cave-2000 --threads 2 --set sim.max_time=60 --replay
"$cli" bench --world cave --robots 1000 --steps 50 --threads 2
# A small study: the memory navigator and the thesis' on the same certified
# traps and gaps (studies/navigation-single.yaml is the full one).
rm -rf out/sweep-smoke
"$cli" sweep studies/smoke.yaml --out out/sweep-smoke --quiet
cat out/sweep-smoke/summary.md
# Real robots, emulated: any free ports, read back from the emulator.
mkdir -p out/hardware
"$cli" x80-emulator --listen 127.0.0.1:0 --scenario hardware/x80-platoon --quiet >out/hardware/emulator.txt &
emulator=$!
trap 'kill "$emulator" 2>/dev/null || true' EXIT
for _ in $(seq 50); do
  [ "$(grep -c ' on udp://' out/hardware/emulator.txt || true)" -ge 3 ] && break
  sleep 0.1
done
links=()
while read -r _ name _ url; do links+=(--robot "$name=${url#udp://}"); done < <(grep ' on udp://' out/hardware/emulator.txt)
"$cli" run hardware/x80-platoon --backend x80 "${links[@]}" --out out/hardware/x80-platoon
kill -INT "$emulator"
wait "$emulator" || true
trap - EXIT
echo
echo "Open out/thesis/*/replay.html in a browser; pictures are out/thesis/*/final.png;"
echo "the study's rows, tables and plots are in out/sweep-smoke"
