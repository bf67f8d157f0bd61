#!/usr/bin/env bash
# Rewrites the image-test baselines (tests/image/baselines/*.png) from the current renderer.
# Explicit on purpose: the image tests never update baselines on their own. LOOK at every
# rewritten PNG (git diff --stat, an image viewer) before committing it.
#   scripts/update-baselines.sh [build-dir]   (default: build)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
cmake --build "$build" --target image_render_figures -j2
ROCKSLIDE_UPDATE_BASELINES=1 "$build/tests/image_render_figures" --gtest_filter='RenderFigures.*:-*Tolerance*:*Deterministic*'
git -C "$here" status --short tests/image/baselines
