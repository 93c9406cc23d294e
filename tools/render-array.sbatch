#!/bin/bash
# A shot on a Slurm cluster: each task of the job array renders its own contiguous chunk of the frames, so no
# other coordination is needed. Frames already written are skipped, so a re-queued array resumes.
#
#   sbatch --array=0-23 tools/render-array.sbatch SCENE.json OUT_DIR [A-B[:STEP]] [filiform-render options...]
#
# without A-B, the scene's own range (its camera or light keys, or its turntable: --frame-range scene);
# writes OUT_DIR/frame.%04d.exr (FILIFORM_EXT=png for PNG). FILIFORM_RENDER names the binary (default: the build
# next to this script). The exit status is filiform-render's: non-zero when any frame of the task failed.
#SBATCH --job-name=filiform
#SBATCH --output=filiform-%A_%a.log
#SBATCH --cpus-per-task=2
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-N render-array.sbatch SCENE.json OUT_DIR [A-B[:STEP]] [options...]" >&2
  exit 2
fi
scene=$1 out=$2
shift 2
range=scene
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then
  range=$1
  shift
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# Under sbatch the script runs from a spool copy: the submit directory is where the paths were meant.
[ -n "${SLURM_SUBMIT_DIR:-}" ] && cd "$SLURM_SUBMIT_DIR" && here=${FILIFORM_TOOLS:-$here}
render=${FILIFORM_RENDER:-$here/../build/apps/filiform-render}
mkdir -p "$out"
exec "$render" "$scene" --frame-range "$range" --slurm-array --skip-existing -o "$out/frame.%04d.${FILIFORM_EXT:-exr}" "$@"
