#!/usr/bin/env bash
# Compares flypath's answer on every glTF under the given folders (default: Debian's
# assimp-testmodels) with the Khronos glTF validator's (docs/own_model.md "Against the Khronos
# validator"): one line a file with the validator's error and warning codes, flypath's exit code,
# its warning count and the first line it printed. A manual check, not part of the test suite:
# it needs node and the validator from npm (`npm install gltf-validator` in VALIDATOR_DIR).
#   scripts/validator_compare.sh [FOLDER...]
# FLYPATH_BINARY (default build/flypath); VALIDATOR_DIR (default the current folder) holds
# node_modules/gltf-validator.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
binary=${FLYPATH_BINARY:-$root/build/flypath}
export NODE_PATH=${VALIDATOR_DIR:-$PWD}/node_modules
[ $# -gt 0 ] || set -- /usr/share/assimp/models/glTF2 /usr/share/assimp/models/glTF
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
find "$@" \( -name '*.gltf' -o -name '*.glb' \) | sort | while read -r file; do
  verdict=$(timeout 60 node "$root/scripts/khronos_validate.js" "$file")
  answer=$(timeout 120 "$binary" still --model "$file" --camera 30,auto,auto,20 --size 32x18 \
    -o "$out/still.png" 2>&1)
  code=$?
  warnings=$(grep -c "warning:" <<<"$answer")
  first=$(grep -v "^load:\|^render" <<<"$answer" | head -n 1 | cut -c1-220)
  printf '%s\t%s\trc=%s\twarnings=%s\t%s\n' "$file" "$verdict" "$code" "$warnings" "$first"
done
