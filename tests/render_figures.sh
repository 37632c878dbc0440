#!/usr/bin/env bash
# Renders every SVG the tools write to PNG for looking at (not a CI step):
# the paper's figures, the fault campaign, a step and a sine run, and an
# aquabench jitter histogram.
# usage: tests/render_figures.sh [BUILD_DIR] [OUT_DIR]   (defaults build/host, out/figures)
set -euo pipefail
build=${1:-build/host}; out=${2:-out/figures}
command -v rsvg-convert >/dev/null || { echo "render_figures: needs rsvg-convert (apt-get install -y librsvg2-bin)" >&2; exit 2; }
mkdir -p "$out"
"$build/bin/aquasim" paper --out "$out" >/dev/null
"$build/bin/aquasim" faults --out "$out" >/dev/null
"$build/bin/aquasim" run --scenario long --estimator differentiator --kp 2000 --svg "$out/run_long.svg" >/dev/null
"$build/bin/aquasim" run --start 0.25 --sine 0.01:1 --duration 3 --svg "$out/run_sine.svg" >/dev/null
"$build/bin/aquabench" jitter --seconds 2 --priority 0 --svg "$out/jitter.svg" >/dev/null
for f in "$out"/*.svg; do rsvg-convert -w 1200 "$f" -o "${f%.svg}.png"; done
echo "render_figures: $(ls "$out"/*.png | wc -l) PNGs in $out"
