# shellcheck shell=bash
# Shared by tests/tools/slurm_test.sh and tests/tools/sweep_parallel_test.sh (sourced, not run).
# FUSELAB_SOURCE_DIR and FUSELAB_BINARY come from tests/CMakeLists.txt.

# Sweep options of every run in these tests: small (two repetitions, no snapshots), the same for the
# sharded sweeps and the unsharded reference run.
SWEEP_OPTS=(--reps 2 --no-snapshots)

fail() { echo "FAIL: $*" >&2; exit 1; }
say() { echo "[$(date -u +%H:%M:%S)] $*"; }

# install_debian PACKAGE...: apt-get installs the packages that are missing (through sudo when not
# root) without starting any of their services: for the install a /usr/sbin/policy-rc.d that exits
# 101 ("action forbidden", honoured by invoke-rc.d and deb-systemd-invoke) stands in, and afterwards
# whatever was there before (or nothing) is put back.
install_debian() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  say "installing ${missing[*]} from Debian (services not started)"
  local sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  local policy=/usr/sbin/policy-rc.d saved=/usr/sbin/policy-rc.d.fuselab-saved
  if [ -e "$policy" ] && [ ! -e "$saved" ]; then $sudo mv "$policy" "$saved"; fi
  # shellcheck disable=SC2016
  printf '#!/bin/sh\n# FuseLab tests: no service starts while they install packages\nexit 101\n' |
    $sudo tee "$policy" >/dev/null
  $sudo chmod 755 "$policy"
  local rc=0
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq || rc=$?
  [ $rc = 0 ] && { $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null || rc=$?; }
  if [ -e "$saved" ]; then $sudo mv -f "$saved" "$policy"; else $sudo rm -f "$policy"; fi
  [ $rc = 0 ] || fail "apt-get install ${missing[*]} failed (exit $rc)"
}

# same_bytes A B: the files the tests compare, byte for byte.
same_bytes() {
  local f
  for f in table1.json validation.csv; do
    [ -s "$1/$f" ] || fail "$1/$f missing or empty"
    cmp "$1/$f" "$2/$f" || fail "$1/$f differs from $2/$f"
  done
}

# reference_run DIR: the unsharded `fuselab paper` with the sweeps' options, run like the shards from a
# folder outside the checkout (provenance names the inputs as found: config/... from inside the
# checkout, the absolute path from elsewhere).
reference_run() {
  local t0; t0=$(date +%s)
  (cd "$(dirname "$1")" && "$FUSELAB_BINARY" paper --jobs 2 --out "$1" --force "${SWEEP_OPTS[@]}") >"$1.log" 2>&1 ||
    fail "reference run failed: $(tail -n 3 "$1.log")"
  say "reference run (fuselab paper ${SWEEP_OPTS[*]}): $(( $(date +%s) - t0 )) s"
}
