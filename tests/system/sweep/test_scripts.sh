#!/usr/bin/env bash
# The cluster scripts (tb/scripts/sweep-slurm.sh, sweep-parallel.sh): both parse (bash -n), and
# their local equivalents run a tiny sharded sweep (2 points, 1 frame, 2 shards) whose merge
# equals the unsharded sweep's results.csv and summary.md.
#   test_scripts.sh DM642TB SCRATCH_DIR
set -euo pipefail
dm642tb=$1 scratch=$2
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
scenario=$repo/traces/default/scenario.yaml
# shellcheck disable=SC2054 # the commas are the grid levels
args=("$scenario" --grid cpu.clock_mhz=500,720 --set run.frames=1)

bash -n "$repo/tb/scripts/sweep-slurm.sh"
bash -n "$repo/tb/scripts/sweep-parallel.sh"
rm -rf "$scratch"
mkdir -p "$scratch"
"$dm642tb" sweep "${args[@]}" --jobs 2 --out "$scratch/whole" 2>"$scratch/whole.log" ||
    { cat "$scratch/whole.log" >&2; exit 1; }
for script in slurm parallel; do
    if [ $script = slurm ]; then
        DM642TB=$dm642tb "$repo/tb/scripts/sweep-slurm.sh" local 2 "$scratch/$script" -- \
            "${args[@]}" 2>"$scratch/$script.log"
    else
        DM642TB=$dm642tb "$repo/tb/scripts/sweep-parallel.sh" 2 "$scratch/$script" local -- \
            "${args[@]}" 2>"$scratch/$script.log"
    fi || { cat "$scratch/$script.log" >&2; exit 1; }
    for f in results.csv summary.md; do
        cmp "$scratch/whole/$f" "$scratch/$script/merged/$f" ||
            { echo "$script: merged $f differs from the unsharded sweep" >&2; exit 1; }
    done
    [ -f "$scratch/$script/shard-1/points/p0000/report.json" ]
    [ -f "$scratch/$script/shard-2/points/p0001/report.json" ]
    [ ! -e "$scratch/$script/shard-1/points/p0001" ]
done
echo "sweep scripts: local equivalents merged equal the unsharded sweep"
