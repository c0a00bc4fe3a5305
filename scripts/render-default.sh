#!/usr/bin/env bash
# Quick start, first command: installs what is missing, builds Release, and renders
# the default fly-in (flightpaths/missile-complex-fly-in.toml) into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
./build/src/app/aeoss render flightpaths/missile-complex-fly-in.toml --out out
echo "frames are in out/missile-complex-fly-in/ (manifest.json lists them);"
echo "  make a video: ffmpeg -framerate 30 -i out/missile-complex-fly-in/frame_%04d.png -pix_fmt yuv420p fly-in.mp4"
