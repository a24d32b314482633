#!/usr/bin/env bash
# tools/sweep-parallel with GNU parallel (ctest label `parallel`; docs/reliability.md, Sweeps).
#
# Usage: tests/tools/sweep_parallel_test.sh DIR
# Installs Debian's `parallel` when missing, then in DIR (made afresh):
#   1. `tools/sweep-parallel paper 3 OUT --reps 2 --no-snapshots`: the merged table1.json and
#      validation.csv must be the bytes of an unsharded `fuselab paper` with the same options;
#   2. the same sweep into a new OUT with shard 2 killed (FUSELAB_KILL_AT=unit_files:2, SIGKILL from
#      inside at its second unit, src/core/kill_point.h): the sweep must fail without merging, and GNU
#      parallel stops the other shards; run again, it must continue (shard 2 keeps its finished unit:
#      the same file, same inode) and give the same bytes.
set -euo pipefail
dir="${1:?DIR}"
: "${FUSELAB_SOURCE_DIR:?}" "${FUSELAB_BINARY:?}"
# shellcheck source=tests/tools/sweep_common.sh
source "$FUSELAB_SOURCE_DIR/tests/tools/sweep_common.sh"
sweep="$FUSELAB_SOURCE_DIR/tools/sweep-parallel"

install_debian parallel
command -v parallel >/dev/null || fail "GNU parallel not on PATH after installing it"
rm -rf "$dir"
mkdir -p "$dir"
cd "$dir"
reference_run "$dir/ref"

# 1. three shards, merged
t0=$(date +%s)
FUSELAB="$FUSELAB_BINARY" "$sweep" paper 3 out1 "${SWEEP_OPTS[@]}" >sweep1.log 2>&1 ||
  fail "sweep 1 failed: $(tail -n 5 sweep1.log)"
same_bytes out1 ref
say "sweep 1 (3 shards + merge) identical to the unsharded run: $(( $(date +%s) - t0 )) s"

# 2. shard 2 killed at its second unit, then the sweep run again
cat >fuselab-kill-shard2 <<EOF
#!/usr/bin/env bash
# FUSELAB for the interrupted sweep: shard 2 sends itself SIGKILL at its second unit
case " \$* " in *" --shard 2/3 "*) export FUSELAB_KILL_AT=unit_files:2 ;; esac
exec $FUSELAB_BINARY "\$@"
EOF
chmod +x fuselab-kill-shard2
t0=$(date +%s)
rc=0
FUSELAB="$dir/fuselab-kill-shard2" "$sweep" paper 3 out2 "${SWEEP_OPTS[@]}" >sweep2a.log 2>&1 || rc=$?
[ "$rc" = 1 ] || fail "the interrupted sweep exited $rc, not 1: $(tail -n 5 sweep2a.log)"
[ ! -e out2 ] || fail "the interrupted sweep merged into out2"
[ ! -e out2.shards/shard-2/manifest.json ] || fail "shard 2 finished although killed"
ls -i out2.shards/shard-2/units >kept-units.txt
[ -s kept-units.txt ] || fail "shard 2 finished no unit before it was killed"
say "interrupted: shard 2 killed with $(wc -l <kept-units.txt) unit(s) finished ($(ls out2.shards/shard-1/units | wc -l) and $(ls out2.shards/shard-3/units | wc -l) in shards 1 and 3)"
FUSELAB="$FUSELAB_BINARY" "$sweep" paper 3 out2 "${SWEEP_OPTS[@]}" >sweep2b.log 2>&1 ||
  fail "the sweep run again failed: $(tail -n 5 sweep2b.log)"
same_bytes out2 ref
while read -r inode name; do
  [ "$(stat -c %i "out2.shards/shard-2/units/$name")" = "$inode" ] || fail "unit $name of shard 2 was run again"
done <kept-units.txt
total=$(ls out2.shards/shard-2/units | wc -l)
[ "$(wc -l <kept-units.txt)" -lt "$total" ] || fail "shard 2 had every unit when killed"
say "sweep 2 (killed, run again: $(wc -l <kept-units.txt) of $total units of shard 2 kept) identical: $(( $(date +%s) - t0 )) s"
