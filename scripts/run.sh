#!/usr/bin/env bash
# Installs what is missing, builds Release into build/, and runs the main job on the built-in
# shipwreck scene: a fly-through video, keyframe stills, a glTF camera and a report in out/demo/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
cd "$root"
build/flypath run --out out/demo "$@"
echo "flypath: results in $root/out/demo/"
