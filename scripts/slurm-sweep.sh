#!/usr/bin/env bash
# Submits a sweep to Slurm as a job array, one shard per task, plus a merge job that runs when every
# task has succeeded (--dependency=afterok). Prints "<array job id> <merge job id>".
#   scripts/slurm-sweep.sh [--shards N] [--cpus C] [--quadlab PATH] SWEEP.json OUTDIR [-- SBATCH ARGS...]
# OUTDIR (on a filesystem every node sees) gets rows-<i>.jsonl and shard-<i>.log per task, and
# aggregates.json and merge.log from the merge job: the same aggregates as
# `quadlab sweep SWEEP.json` on one machine.
set -euo pipefail

shards=4
cpus=1
quadlab="${QUADLAB:-}"
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="$2"; shift 2;;
    --cpus) cpus="$2"; shift 2;;
    --quadlab) quadlab="$2"; shift 2;;
    -h|--help) sed -n '2,7p' "$0"; exit 0;;
    *) break;;
  esac
done
[ $# -ge 2 ] || { echo "usage: $0 [--shards N] [--cpus C] [--quadlab PATH] SWEEP.json OUTDIR [-- SBATCH ARGS...]" >&2; exit 2; }
sweep="$(realpath "$1")"
mkdir -p "$2"
out="$(realpath "$2")"
shift 2
[ "${1:-}" = "--" ] && shift
extra=("$@")
case "$shards" in ''|*[!0-9]*|0) echo "$0: --shards must be a positive integer" >&2; exit 2;; esac
if [ -z "$quadlab" ]; then
  quadlab="$(command -v quadlab || true)"
  [ -n "$quadlab" ] || quadlab="$(cd "$(dirname "$0")/.." && pwd)/build/server/quadlab"
fi
quadlab="$(realpath "$quadlab")"
[ -x "$quadlab" ] || { echo "$0: no quadlab binary at $quadlab (set --quadlab or QUADLAB)" >&2; exit 2; }

# Each task runs shard $SLURM_ARRAY_TASK_ID of $shards on the CPUs it was given.
array=$(sbatch --parsable --job-name=quadlab-sweep --array="0-$((shards - 1))" --cpus-per-task="$cpus" \
  --output="$out/shard-%a.log" "${extra[@]}" \
  --wrap "exec '$quadlab' sweep '$sweep' --shard \"\$SLURM_ARRAY_TASK_ID/$shards\" --jobs $cpus --out '$out/rows-'\"\$SLURM_ARRAY_TASK_ID\".jsonl")
array="${array%%;*}"
# The merge refuses to run on fewer row files than shards.
merge=$(sbatch --parsable --job-name=quadlab-sweep-merge --dependency="afterok:$array" --output="$out/merge.log" \
  "${extra[@]}" \
  --wrap "set -e; n=\$(ls '$out'/rows-*.jsonl | wc -l); [ \"\$n\" -eq $shards ] || { echo \"\$n of $shards shards\" >&2; exit 1; }; \
'$quadlab' sweep merge '$out'/rows-*.jsonl > '$out/aggregates.json.part' && mv '$out/aggregates.json.part' '$out/aggregates.json'")
merge="${merge%%;*}"
echo "$array $merge"
