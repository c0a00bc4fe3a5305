#!/usr/bin/env bash
# Renders a sequence on a Slurm cluster: a job array whose tasks each render one chunk
# of frames (`aeoss render --frames A-B`), then one job that assembles the sequence
# (`aeoss render --resume`: decodes every frame, renders any that is missing or
# invalid, and writes the whole manifest) and, with AEOSS_VIDEO=1, the video. Frames
# are deterministic, so the chunks give the same bytes as one run on one machine.
#
#   scripts/slurm-render.sh submit   FLIGHTPATH [CHUNK] [-- RENDER_OPTIONS...]
#   scripts/slurm-render.sh commands FLIGHTPATH [CHUNK] [-- RENDER_OPTIONS...]
#   scripts/slurm-render.sh chunk    FLIGHTPATH CHUNK [INDEX] [-- RENDER_OPTIONS...]
#   scripts/slurm-render.sh assemble FLIGHTPATH [-- RENDER_OPTIONS...]
#
# submit    sbatch the array (one task per CHUNK frames, default 24) and the assembly
#           job, which waits for the whole array (afterok).
# commands  print, one per line, the shell commands the array tasks and the assembly
#           would run, to run them elsewhere (or locally, as tests/app/slurm_test.sh does).
# chunk     render chunk INDEX (default: $SLURM_ARRAY_TASK_ID), 0-based.
# assemble  the final step.
#
# RENDER_OPTIONS go to every `aeoss render` (e.g. --out /scratch/renders --preset flir
# --tape --format png16); the same in every step. Environment: AEOSS (the aeoss
# program; default build/src/app/aeoss beside this script), SBATCH_OPTIONS (extra
# sbatch options, e.g. "--partition=render --cpus-per-task=4"), AEOSS_VIDEO=1.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
aeoss=${AEOSS:-$here/../build/src/app/aeoss}

usage() { sed -n '2,25p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }

[ $# -ge 2 ] || usage
mode=$1 flightpath=$2
shift 2
positional=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do positional+=("$1"); shift; done
[ $# -gt 0 ] && shift  # the "--"
options=("$@")

frame_count() { "$aeoss" render "$flightpath" --count-frames "${options[@]}"; }

chunk_range() {  # chunk_range CHUNK INDEX TOTAL -> "A-B"
  local size=$1 index=$2 total=$3
  local first=$((index * size + 1)) last=$(((index + 1) * size))
  [ "$last" -le "$total" ] || last=$total
  echo "$first-$last"
}

quoted() { printf '%q ' "$@"; echo; }

case $mode in
  chunk)
    [ ${#positional[@]} -ge 1 ] || usage
    size=${positional[0]} index=${positional[1]:-${SLURM_ARRAY_TASK_ID:?no chunk index and no SLURM_ARRAY_TASK_ID}}
    total=$(frame_count)
    exec "$aeoss" render "$flightpath" --frames "$(chunk_range "$size" "$index" "$total")" \
      --threads "${SLURM_CPUS_PER_TASK:-0}" --quiet "${options[@]}"
    ;;
  assemble)
    "$aeoss" render "$flightpath" --resume --threads "${SLURM_CPUS_PER_TASK:-0}" --quiet "${options[@]}"
    if [ "${AEOSS_VIDEO:-0}" = 1 ]; then
      out=out
      for ((i = 0; i < ${#options[@]}; i++)); do [ "${options[$i]}" = --out ] && out=${options[$((i + 1))]}; done
      name=$(sed -n 's/^name *= *"\(.*\)".*/\1/p' "$flightpath" | head -n1)
      "$aeoss" video "$out/${name:-$(basename "$flightpath" .toml)}"
    fi
    ;;
  commands | submit)
    size=${positional[0]:-24}
    total=$(frame_count)
    chunks=$(((total + size - 1) / size))
    if [ "$mode" = commands ]; then
      for ((i = 0; i < chunks; i++)); do quoted "${BASH_SOURCE[0]}" chunk "$flightpath" "$size" "$i" -- "${options[@]}"; done
      quoted "${BASH_SOURCE[0]}" assemble "$flightpath" -- "${options[@]}"
    else
      # shellcheck disable=SC2086
      array=$(sbatch --parsable --array="0-$((chunks - 1))" ${SBATCH_OPTIONS:-} --job-name=aeoss-chunks \
        --wrap "$(quoted "${BASH_SOURCE[0]}" chunk "$flightpath" "$size" -- "${options[@]}")")
      # shellcheck disable=SC2086
      sbatch --parsable --dependency="afterok:${array%%;*}" ${SBATCH_OPTIONS:-} --job-name=aeoss-assemble \
        --wrap "$(quoted "${BASH_SOURCE[0]}" assemble "$flightpath" -- "${options[@]}")"
      echo "submitted $chunks chunks of $size frames (job ${array%%;*}) and the assembly" >&2
    fi
    ;;
  *) usage ;;
esac
