#!/bin/sh
# Runs every fuzz target (or the ones named) for SECONDS each on the stable toolchain, from
# a copy of its committed corpus, and prints executions and coverage per target:
#
#   sh fuzz/run.sh [SECONDS] [TARGET ...]
#
# Needs cargo-fuzz (`cargo install cargo-fuzz`). New inputs go to fuzz/target/corpus, not
# into the committed corpus; a crash is saved under fuzz/artifacts/TARGET/ and stops the
# run with its path.
set -eu
cd "$(dirname "$0")"
seconds=${1:-60}
[ $# -gt 0 ] && shift
targets=${*:-"decode decode_signed world_protocol uai scenario ros_map movingai cbba_bulletin"}
for t in $targets; do
    work="target/corpus/$t"
    mkdir -p "$work"
    cp corpus/"$t"/* "$work"/ 2>/dev/null || true
    log="target/fuzz-$t.log"
    status=0
    RUSTC_BOOTSTRAP=1 cargo fuzz run "$t" -s none "$work" -- \
        -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 >"$log" 2>&1 || status=$?
    echo "$t: $(grep '^Done' "$log" | tail -n 1); $(grep -Eo 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -n 1)"
    if [ "$status" -ne 0 ]; then
        echo "$t: stopped with status $status; see fuzz/$log and fuzz/artifacts/$t/" >&2
        exit "$status"
    fi
done
