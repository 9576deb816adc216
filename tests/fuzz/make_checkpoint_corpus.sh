#!/usr/bin/env bash
# Seed corpus for fuzz/checkpoint_fuzzer: real checkpoints of every scene in configs/, written by
# a short run of each at 16 x 16 cells (the fuzzer's own scene is configs/dam_break.yaml at that
# size), after frames 1 and 2.
#   usage: tests/fuzz/make_checkpoint_corpus.sh TIDE_BINARY CORPUS_DIR
set -euo pipefail
cd "$(dirname "$0")/../.."
tide=$1
corpus=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$corpus"
for scene in configs/*.yaml; do
  name=$(basename "$scene" .yaml)
  "$tide" run "$scene" --out "$work/$name" --frames 2 --threads 1 --particle-format none --quiet \
    --set domain.resolution=[16,16] --set output.checkpoint_every=1
  for ckpt in "$work/$name"/checkpoints/*.ckpt; do
    cp "$ckpt" "$corpus/${name}_$(basename "$ckpt")"
  done
done
ls "$corpus" | wc -l | xargs echo "checkpoints in $corpus:"
