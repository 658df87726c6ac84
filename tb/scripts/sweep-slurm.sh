#!/usr/bin/env bash
# A dm642tb sweep spread over a Slurm cluster: one array task per shard, then a merge job that
# waits for all of them (docs/what-if.md "Beyond one machine"). Assumes the repository and OUT
# are on a file system every node sees.
#
#   tb/scripts/sweep-slurm.sh submit N OUT -- SCENARIO --grid k=v1,v2 ... [--set k=v]...
#       sbatch --array=1-N of this script (role "shard"), then sbatch of the merge with
#       --dependency=afterany on the array; results in OUT/merged/.
#   tb/scripts/sweep-slurm.sh local N OUT -- SCENARIO --grid ...
#       the same shards and merge, one after the other on this machine, with the variables
#       Slurm would set: the local equivalent (ctest runs it on a tiny sweep).
#
# Environment: DM642TB (default build/release/bin/dm642tb of this repository), SBATCH_ARGS
# (extra sbatch options, e.g. "--partition=short --time=00:30:00").
# A shard's `--jobs` is SLURM_CPUS_PER_TASK (sbatch --cpus-per-task), default 1.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
dm642tb=${DM642TB:-$repo/build/release/bin/dm642tb}

usage() {
    sed -n '2,17p' "${BASH_SOURCE[0]}" >&2
    exit 2
}

role=${1:-}
[ -n "$role" ] || usage
shift

run_shard() {  # OUT -- ARGS; reads SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT
    local out=$1
    shift
    [ "${1:-}" = "--" ] && shift
    local i=${SLURM_ARRAY_TASK_ID:?not inside a Slurm array task}
    local n=${SLURM_ARRAY_TASK_COUNT:?not inside a Slurm array task}
    # Exit 1 (a point without a report) must not stop the merge; the merge reports it.
    "$dm642tb" sweep "$@" --shard "$i/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
        --out "$out/shard-$i" || [ $? -eq 1 ]
}

run_merge() {  # N OUT
    local n=$1 out=$2 inputs=()
    for ((i = 1; i <= n; i++)); do
        inputs+=("$out/shard-$i")
    done
    "$dm642tb" sweep-merge "${inputs[@]}" --out "$out/merged"
}

case "$role" in
    submit)
        [ $# -ge 3 ] || usage
        n=$1 out=$2
        shift 2
        mkdir -p "$out"
        # shellcheck disable=SC2086 # SBATCH_ARGS is a list of options
        array=$(sbatch --parsable --array="1-$n" ${SBATCH_ARGS:-} --output="$out/slurm-%A_%a.log" \
            "${BASH_SOURCE[0]}" shard "$out" "$@")
        # shellcheck disable=SC2086
        sbatch --parsable --dependency="afterany:${array%%;*}" ${SBATCH_ARGS:-} \
            --output="$out/slurm-merge-%j.log" "${BASH_SOURCE[0]}" merge "$n" "$out"
        echo "sweep-slurm: array job $array ($n shards), merge into $out/merged" >&2
        ;;
    shard)
        run_shard "$@"
        ;;
    merge)
        [ $# -eq 2 ] || usage
        run_merge "$1" "$2"
        ;;
    local)
        [ $# -ge 3 ] || usage
        n=$1 out=$2
        shift 2
        for ((task = 1; task <= n; task++)); do
            SLURM_ARRAY_TASK_ID=$task SLURM_ARRAY_TASK_COUNT=$n run_shard "$out" "$@"
        done
        run_merge "$n" "$out"
        ;;
    *)
        usage
        ;;
esac
