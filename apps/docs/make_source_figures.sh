#!/usr/bin/env bash
# Regenerates the README's pictures of the solids-and-sources scenes in apps/docs/img/: six frames of
# each (t = 0, 1, 2 / 3, 4, 5 s), coloured by speed. Needs a build (build/bin/tide) and ffmpeg,
# which tiles the frames and reduces them to a 128-colour palette to keep the files small.
# Square scenes tile 3 x 2; the long channel and wave tank tile 2 x 3.
set -euo pipefail
cd "$(dirname "$0")/../.."
tide=build/bin/tide
work=${TMPDIR:-/tmp}/tide_source_figures
for scene in ${SCENES:-channel_cylinder jet_fill paddle_tank wave_maker water_wheel}; do
  fps=$(sed -n 's/^time: {fps: \([0-9]*\),.*/\1/p' "configs/$scene.yaml")
  case $scene in
    channel_cylinder|wave_maker) width=400; layout="[0][1]hstack[r0];[2][3]hstack[r1];[4][5]hstack[r2];[r0][r1][r2]vstack=inputs=3" ;;
    *) width=240; layout="[0][1][2]hstack=inputs=3[top];[3][4][5]hstack=inputs=3[bottom];[top][bottom]vstack" ;;
  esac
  "$tide" run "configs/$scene.yaml" --out "$work/$scene" --force --threads 2 --particle-format none \
    --render png --set output.every="$fps" --set output.render_width="$width" \
    --set time.frames=$((5 * fps)) --quiet
  inputs=()
  for t in 0 1 2 3 4 5; do inputs+=(-i "$work/$scene/frames/$(printf %05d $((t * fps))).png"); done
  ffmpeg -nostdin -loglevel error -y "${inputs[@]}" -filter_complex \
    "$layout,split[a][b];[a]palettegen=max_colors=128[p];[b][p]paletteuse=dither=none" \
    "apps/docs/img/$scene.png"
done
ls -l apps/docs/img
