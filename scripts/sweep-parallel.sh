#!/bin/bash
# A sweep over several hosts with GNU parallel: one shard per host slot,
# each written on its host, copied back and merged here (docs/sweeps.md,
# "Shards").
#
#   scripts/sweep-parallel.sh study.yaml out/study host1,host2,host3
#
# Every host needs formation on its PATH (or $FORMATION) and the spec and
# the scenario files it names at the same path as here. Run it again after
# a failure: each shard resumes from its rows.
set -euo pipefail
spec=${1:?usage: sweep-parallel.sh SPEC.yaml OUT_DIR HOST[,HOST...]}
out=${2:?usage: sweep-parallel.sh SPEC.yaml OUT_DIR HOST[,HOST...]}
hosts=${3:?usage: sweep-parallel.sh SPEC.yaml OUT_DIR HOST[,HOST...]}
formation=${FORMATION:-formation}
spec=$(realpath "$spec")
IFS=, read -r -a host_list <<<"$hosts"
n=${#host_list[@]}
mkdir -p "$out"
# One job per host (-j1 on each): a shard uses every core of its host.
# --return copies the shard's directory back; --cleanup removes it there.
seq 1 "$n" | parallel --sshlogin "$hosts" -j1 --workdir ... \
  --return "shard-{}-of-$n" --cleanup \
  "$formation sweep '$spec' --shard {}/$n --out shard-{}-of-$n --quiet"
# parallel --return puts them in the current directory.
for k in $(seq 1 "$n"); do rm -rf "$out/shard-$k-of-$n"; mv "shard-$k-of-$n" "$out/"; done
"$formation" sweep merge "$out"/shard-*-of-"$n" --out "$out/all"
