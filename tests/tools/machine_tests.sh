#!/usr/bin/env bash
# The tests that need the machine's powers (ctest label `machine`: mount and user namespaces, signals,
# child processes, ffmpeg, the temp dir), run where a user may run them rather than as root on a full
# machine (docs/reliability.md, "Where the tests run"). Run by .ci/run as root, after tools/test.
#
#   tests/tools/machine_tests.sh user   BUILD_DIR   as an unprivileged user made for it (fuselab-tests)
#   tests/tools/machine_tests.sh chroot BUILD_DIR   as root in a minimal Debian 12 chroot (debootstrap
#                                                   --variant=minbase) with the clone bound in
#
# Both must pass, not skip: Debian 12 gives unprivileged users a user namespace, and root in a chroot
# a mount namespace. Every mount the chroot step makes is made in a mount namespace of its own
# (unshare --mount --propagation private), so it is gone when the step ends, whatever way it ends.
set -euo pipefail
mode="${1:?usage: machine_tests.sh user|chroot BUILD_DIR}"
build="$(realpath "${2:?usage: machine_tests.sh user|chroot BUILD_DIR}")"
src="$(realpath "$(dirname "$0")/../..")"
[ "$(id -u)" = 0 ] || { echo "machine_tests.sh: run as root (it makes a user, or a chroot)" >&2; exit 2; }
[ -x "$build/fuselab" ] || { echo "machine_tests.sh: no fuselab in $build: build first (tools/setup)" >&2; exit 2; }
ctest_args=(-L machine -j 2 --output-on-failure --no-tests=error)

# Every folder above $1 searchable by others (a clone under /root is not): the ones changed are put
# back by the trap.
restore=()
open_path() {
  local d="$1"
  while [ "$d" != / ]; do
    if [ "$(stat -c %A "$d" | cut -c10)" != x ] && [ "$(stat -c %A "$d" | cut -c10)" != t ]; then
      restore+=("$(stat -c %a "$d") $d")
      chmod o+x "$d"
    fi
    d="$(dirname "$d")"
  done
}
put_back() {
  local entry
  for entry in ${restore[@]+"${restore[@]}"}; do chmod "${entry%% *}" "${entry#* }"; done
}

case "$mode" in
user)
  user=fuselab-tests
  id -u "$user" >/dev/null 2>&1 || useradd --create-home --shell /bin/bash "$user"
  trap put_back EXIT
  open_path "$build"
  open_path "$src"
  # ctest keeps its log in BUILD/Testing: the user's own copy of that folder, as in the user's clone
  testing="$build/Testing"
  mkdir -p "$testing"
  saved_owner="$(stat -c %u:%g "$testing")"
  chown -R "$user:" "$testing"
  trap 'chown -R "$saved_owner" "$testing"; put_back' EXIT
  echo "machine_tests: ctest -L machine as $(id -un "$user") (uid $(id -u "$user")), no capabilities"
  runuser -u "$user" -- env -i PATH=/usr/bin:/bin HOME="$(getent passwd "$user" | cut -d: -f6)" LANG=C.UTF-8 \
    ctest --test-dir "$build" "${ctest_args[@]}"
  ;;
chroot)
  command -v debootstrap >/dev/null || {
    sudo=""; [ "$(id -u)" = 0 ] || sudo=sudo
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends debootstrap >/dev/null
  }
  root="$(mktemp -d "${FUSELAB_CHROOT_DIR:-/var/tmp}/fuselab-chroot.XXXXXX")"
  chmod 755 "$root"  # a system's / (mktemp made it 0700: no user but root could reach a file)
  trap 'rm -rf --one-file-system "$root" "$root.log"' EXIT
  # the Debian packages of every shared library the labelled tests' binaries link, the two that FuseLab
  # loads at run time (libOSMesa by dlopen, PLplot's pngcairo driver as a plug-in), ffmpeg (the video
  # tests' encoder and ffprobe) and cmake (ctest), installed into the chroot by its own apt
  mapfile -t libs < <(ldd "$build/fuselab" "$build"/tests/test_app "$build"/tests/test_demo |
    awk '/=> \// {print $3}' | sort -u)
  packages=(libosmesa6 plplot-driver-cairo ffmpeg cmake)
  for l in "${libs[@]}"; do
    p="$( { dpkg -S "$(realpath "$l")" 2>/dev/null || dpkg -S "${l#/usr}" 2>/dev/null || dpkg -S "$l" 2>/dev/null || true; } | head -1)"
    [ -n "$p" ] && packages+=("${p%%:*}")
  done
  mapfile -t packages < <(printf '%s\n' "${packages[@]}" | sort -u)
  mirror="$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)"
  mirror="${mirror:-http://deb.debian.org/debian}"
  t=$(date +%s)
  debootstrap --variant=minbase bookworm "$root" "$mirror" >"$root.log" 2>&1 || { tail -20 "$root.log" >&2; exit 1; }
  echo "machine_tests: debootstrap --variant=minbase bookworm took $(( $(date +%s) - t )) s"
  # the step's own mount namespace: /proc, /dev and the clone bound in, gone when the step ends
  unshare --mount --propagation private bash -euo pipefail -c '
    root="$1"; src="$2"; build="$3"; shift 3
    mount -t proc proc "$root/proc"
    mount --rbind /dev "$root/dev"
    cp /etc/resolv.conf "$root/etc/resolv.conf"
    t=$(date +%s)
    chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin DEBIAN_FRONTEND=noninteractive \
      sh -c "apt-get update -qq && apt-get install -y -qq --no-install-recommends $* >/dev/null"
    echo "machine_tests: the chroot'"'"'s runtime packages took $(( $(date +%s) - t )) s ($#)"
    mkdir -p "$root$src"
    mount --bind "$src" "$root$src"
    if [ "${build#"$src"/}" = "$build" ]; then mkdir -p "$root$build"; mount --bind "$build" "$root$build"; fi
    echo "machine_tests: ctest -L machine as root in the chroot $root (its / no mount point)"
    chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8 \
      ctest --test-dir "$build" -L machine -j 2 --output-on-failure --no-tests=error
  ' bash "$root" "$src" "$build" "${packages[@]}"
  ;;
*)
  echo "machine_tests.sh: unknown mode '$mode' (user or chroot)" >&2
  exit 2
  ;;
esac
