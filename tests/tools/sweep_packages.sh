#!/usr/bin/env bash
# Installs the Debian packages of the sweep tests when missing (ctest fixture sweep_packages, so that
# one apt-get runs before tests/tools/slurm_test.sh and tests/tools/sweep_parallel_test.sh, never two
# at once): slurm-wlm and munge for the Slurm cluster, parallel for tools/sweep-parallel. No service of
# theirs is started (install_debian in tests/tools/sweep_common.sh).
set -euo pipefail
: "${FUSELAB_SOURCE_DIR:?}"
# shellcheck source=tests/tools/sweep_common.sh
source "$FUSELAB_SOURCE_DIR/tests/tools/sweep_common.sh"
install_debian slurm-wlm munge parallel
