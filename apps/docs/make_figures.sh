#!/usr/bin/env bash
# Regenerates the README's pictures in apps/docs/img/: six frames of each of the seed's four scenes
# (t = 0, 0.5, 1 / 2, 4, 8 s in two rows, like the seed's figures 10-13) and the plot of the dam
# break's run. Needs a build (build/bin/tide) and ffmpeg, which tiles the frames and reduces them
# to a 128-colour palette to keep the files small.
set -euo pipefail
cd "$(dirname "$0")/../.."
tide=build/bin/tide
work=${TMPDIR:-/tmp}/tide_figures
frames=(00000 00030 00060 00120 00240 00480)
for scene in ${SCENES:-dam_break dam_break_viscous double_dam_break water_drop}; do
  "$tide" run "configs/$scene.yaml" --out "$work/$scene" --force --threads 1 --particle-format none \
    --render png --set output.every=30 --set output.render_width=300 --quiet
  inputs=()
  for f in "${frames[@]}"; do inputs+=(-i "$work/$scene/frames/$f.png"); done
  ffmpeg -nostdin -loglevel error -y "${inputs[@]}" -filter_complex \
    "[0][1][2]hstack=inputs=3[top];[3][4][5]hstack=inputs=3[bottom];[top][bottom]vstack,split[a][b];[a]palettegen=max_colors=128[p];[b][p]paletteuse=dither=none" \
    "apps/docs/img/$scene.png"
done
"$tide" plot "$work/dam_break" --out "$work/dam_break_plot.png" --width 1000
ffmpeg -nostdin -loglevel error -y -i "$work/dam_break_plot.png" -filter_complex \
  "split[a][b];[a]palettegen=max_colors=64[p];[b][p]paletteuse=dither=none" \
  apps/docs/img/dam_break_plot.png
ls -l apps/docs/img
