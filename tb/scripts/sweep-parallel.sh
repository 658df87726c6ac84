#!/usr/bin/env bash
# A dm642tb sweep spread over machines with GNU parallel over ssh: one shard per job slot,
# then the merge here (docs/what-if.md "Beyond one machine"). Assumes the repository and OUT
# are at the same path on every host (a shared file system), and passwordless ssh.
#
#   tb/scripts/sweep-parallel.sh N OUT HOSTS -- SCENARIO --grid k=v1,v2 ... [--set k=v]...
#       HOSTS: a GNU parallel --sshloginfile (lines like "4/user@node1": 4 shards at a time
#       there), or "local" for the local equivalent (N shards as background jobs on this
#       machine, no GNU parallel needed; ctest runs it on a tiny sweep).
#   Results in OUT/merged/; each shard in OUT/shard-I/.
#
# Environment: DM642TB (default build/release/bin/dm642tb of this repository), SHARD_JOBS
# (--jobs of each shard, default 1).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
dm642tb=${DM642TB:-$repo/build/release/bin/dm642tb}
jobs=${SHARD_JOBS:-1}

usage() {
    sed -n '2,14p' "${BASH_SOURCE[0]}" >&2
    exit 2
}

[ $# -ge 4 ] || usage
n=$1 out=$2 hosts=$3
shift 3
[ "$1" = "--" ] || usage
shift
mkdir -p "$out"
out=$(cd "$out" && pwd)  # the remote shells start in $HOME

if [ "$hosts" = "local" ]; then
    pids=()
    for ((i = 1; i <= n; i++)); do
        "$dm642tb" sweep "$@" --shard "$i/$n" --jobs "$jobs" --out "$out/shard-$i" \
            2>"$out/shard-$i.log" &
        pids+=($!)
    done
    for pid in "${pids[@]}"; do
        # Exit 1 (a point without a report) is reported by the merge; 2 and 3 stop here.
        wait "$pid" || [ $? -eq 1 ] || { echo "sweep-parallel: a shard failed" >&2; exit 3; }
    done
else
    command -v parallel >/dev/null || {
        echo "sweep-parallel: GNU parallel is not installed (Debian package parallel)" >&2
        exit 2
    }
    # -q quotes the command for the remote shell; --workdir . runs it in this directory there.
    # shellcheck disable=SC2016 # $0/$@ are for the remote sh, not this shell
    parallel -q --sshloginfile "$hosts" --workdir . --halt never --joblog "$out/parallel.log" \
        sh -c '"$0" "$@" || [ $? -eq 1 ]' "$dm642tb" sweep "$@" --shard "{}/$n" --jobs "$jobs" \
        --out "$out/shard-{}" ::: $(seq "$n")
fi

inputs=()
for ((i = 1; i <= n; i++)); do
    inputs+=("$out/shard-$i")
done
"$dm642tb" sweep-merge "${inputs[@]}" --out "$out/merged"
