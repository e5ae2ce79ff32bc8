#!/usr/bin/env bash
# Renders one shard of a fly-through: the frame range comes from the task index of a Slurm job
# array (SLURM_ARRAY_TASK_ID) or a Kubernetes Indexed Job (JOB_COMPLETION_INDEX), or from
# SHARD_INDEX. Shards add up byte-for-byte to the full render, and a re-run resumes.
#
#   scripts/render_shard.sh PATH.json OUT_DIR SHARDS [extra flypath render flags...]
#
# Frame count = round(fps * seconds), 30 x 15 = 450 by default; pass the same --fps/--seconds
# to every shard. When every shard is done, encode the video once:
#   build/flypath render PATH.json -o OUT_DIR --video OUT_DIR/flythrough.mp4
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 PATH.json OUT_DIR SHARDS [flypath render flags...]" >&2
  exit 2
fi
path=$1 out=$2 shards=$3
shift 3
index=${SLURM_ARRAY_TASK_ID:-${JOB_COMPLETION_INDEX:-${SHARD_INDEX:-}}}
if [ -z "$index" ]; then
  echo "$0: no task index (set SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX or SHARD_INDEX)" >&2
  exit 2
fi
flypath=${FLYPATH:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/flypath}

fps=30 seconds=15
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[$i]}" in
    --fps) fps=${args[$((i + 1))]} ;;
    --seconds) seconds=${args[$((i + 1))]} ;;
  esac
done
frames=$(awk -v f="$fps" -v s="$seconds" 'BEGIN { n = int(f * s + 0.5); if (n < 2) n = 2; print n }')
per=$(( (frames + shards - 1) / shards ))
begin=$(( index * per ))
end=$(( begin + per < frames ? begin + per : frames ))
if [ "$begin" -ge "$end" ]; then
  echo "shard $index of $shards: no frames left (sequence has $frames)" >&2
  exit 0
fi
echo "shard $index of $shards: frames $begin..$((end - 1)) of $frames" >&2
exec "$flypath" render "$path" -o "$out" --frames "$begin:$end" "$@"
