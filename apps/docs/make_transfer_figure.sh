#!/usr/bin/env bash
# Regenerates the rotating-container figure and prints the table of the README's "Transfer
# schemes" section: runs tests/scenes/rotating_container_test.cpp with TIDE_TRANSFER_STUDY_CSV
# set, then plots the CSV with /usr/bin/python3 and matplotlib (apps/docs/plot_transfer_comparison.py).
#   apps/docs/make_transfer_figure.sh        the slow test: 200 x 200, 5 revolutions (about 25 CPU
#                                       minutes) -> apps/docs/img/transfer_comparison.{csv,png}
#   apps/docs/make_transfer_figure.sh ci     the default-suite test: 64 x 64, 1 revolution (about
#                                       7 CPU seconds) -> apps/docs/img/transfer_comparison_64.{csv,png}
# Needs the build in build/ (Release for speed).
set -euo pipefail
cd "$(dirname "$0")/../.."
if [[ "${1:-slow}" == ci ]]; then
  filter='RotatingContainer.*' name=transfer_comparison_64
else
  filter='RotatingContainerSlow.*' name=transfer_comparison
fi
cmake --build build --target tide_scene_tests
TIDE_TRANSFER_STUDY_CSV="$PWD/apps/docs/img/$name.csv" build/tests/tide_scene_tests \
  --gtest_filter="$filter" || echo "(the test's assertions failed; plotting anyway)"
/usr/bin/python3 apps/docs/plot_transfer_comparison.py "apps/docs/img/$name.csv" "apps/docs/img/$name.png"
