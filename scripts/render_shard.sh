#!/usr/bin/env bash
# Renders shard I of K of a fly-through (flypath render --shard I/K): I is the task index of a
# Slurm job array (SLURM_ARRAY_TASK_ID), a Kubernetes Indexed Job (JOB_COMPLETION_INDEX) or
# SHARD_INDEX. The frame count comes from the path file (and any --fps/--seconds given), the
# folder's manifest keeps every task on the same settings, a re-run resumes, and the threads
# follow SLURM_CPUS_PER_TASK. docs/scale_out.md has the recipes.
#
#   scripts/render_shard.sh PATH.json OUT_DIR SHARDS [flypath render flags...]
#
# Works as an sbatch script too (Slurm runs a copy from its spool folder): flypath is $FLYPATH,
# else build/flypath beside the submitted script's scripts/ folder, else flypath on PATH.
# When every shard is done, encode once:  flypath encode OUT_DIR -o flythrough.mp4
set -euo pipefail
usage() {
  echo "usage: render_shard.sh PATH.json OUT_DIR SHARDS [flypath render flags...]" >&2
  exit 2
}
[ $# -ge 3 ] || usage
path=$1 out=$2 shards=$3
shift 3
if ! [[ $shards =~ ^[0-9]+$ ]] || [ "$shards" -lt 1 ]; then
  echo "render_shard.sh: SHARDS '$shards': expected a whole number >= 1" >&2
  exit 2
fi
index=${SLURM_ARRAY_TASK_ID:-${JOB_COMPLETION_INDEX:-${SHARD_INDEX:-}}}
if [ -z "$index" ]; then
  echo "render_shard.sh: no task index (set SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX or" \
    "SHARD_INDEX)" >&2
  exit 2
fi
if ! [[ $index =~ ^[0-9]+$ ]] || [ "$index" -ge "$shards" ]; then
  echo "render_shard.sh: task index $index is not a shard of $shards (0..$((shards - 1)))" >&2
  exit 2
fi
# A Slurm array must be exactly 0..SHARDS-1, or some shards would never be rendered.
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ] && [ -n "${SLURM_ARRAY_TASK_MIN:-}" ]; then
  count=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}
  if [ "$SLURM_ARRAY_TASK_MIN" != 0 ] || [ "$SLURM_ARRAY_TASK_MAX" != $((shards - 1)) ] ||
    [ "$count" != "$shards" ]; then
    echo "render_shard.sh: the job array ${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX}" \
      "($count tasks) does not cover shards 0..$((shards - 1)); submit --array=0-$((shards - 1))" >&2
    exit 2
  fi
fi

find_flypath() {
  if [ -n "${FLYPATH:-}" ]; then
    echo "$FLYPATH"
    return
  fi
  local here candidates=()
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
  candidates+=("$here/../build/flypath")
  # Under sbatch this file is a copy in the spool folder; the job's Command is the original.
  if [ -n "${SLURM_JOB_ID:-}" ] && command -v scontrol >/dev/null; then
    local submitted
    submitted=$(scontrol show job "$SLURM_JOB_ID" 2>/dev/null | sed -n 's/^ *Command=\([^ ]*\).*/\1/p' | head -n 1)
    if [ -n "$submitted" ]; then
      case $submitted in
        /*) ;;
        *) submitted=${SLURM_SUBMIT_DIR:-.}/$submitted ;;
      esac
      candidates+=("$(dirname "$submitted")/../build/flypath")
    fi
  fi
  for candidate in "${candidates[@]}"; do
    if [ -x "$candidate" ]; then
      echo "$candidate"
      return
    fi
  done
  command -v flypath || true
}
flypath=$(find_flypath)
if [ -z "$flypath" ] || [ ! -x "$flypath" ]; then
  echo "render_shard.sh: cannot find flypath; set FLYPATH=/path/to/flypath" >&2
  exit 2
fi
echo "render_shard.sh: shard $index of $shards on $(hostname) with $flypath" >&2
exec "$flypath" render "$path" -o "$out" --shard "$index/$shards" "$@"
