#!/usr/bin/env bash
# The main job: build spanshade, then produce the accuracy summary of every method.
# (Replaced by the full benchmark report once `spanshade bench` lands.)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
build/bin/spanshade accuracy
