#pragma once
/// \file A mount namespace of the test process's own, for the tests that mount a small tmpfs (a full
/// disk) or a read-only bind mount: as root, unshare(CLONE_NEWNS); as any other user, a user namespace
/// in which that user is root (unshare(CLONE_NEWUSER | CLONE_NEWNS), uid and gid maps written), where
/// Linux lets an unprivileged user mount a tmpfs and bind mounts. No mount made there is seen outside.
///
/// `/` need not be a mount point (in a chroot it is not): when `mount --make-rprivate /` fails with
/// EINVAL, private_scope() makes a bind mount of the test's own folder onto itself, private, and the
/// test mounts below it. Where no namespace can be made because the kernel refuses unprivileged user
/// namespaces (a sysctl the administrator set, or a chroot, where the kernel refuses CLONE_NEWUSER to
/// all but root), the verdict is a skip naming that feature; any other failure is a failure.
#include <sched.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace fuselab::test {

/// What entering the namespace gave: entered (error and skip empty), a skip with the kernel feature
/// that is missing, or an error.
struct MountNamespace {
  std::string error;  ///< why it failed, where it should have worked
  std::string skip;   ///< the missing kernel feature, where it cannot work on this machine
  bool in_user_namespace = false;  ///< entered through a user namespace (the user is not root)
  bool root_private = false;       ///< `/` was made private
  /// Mounts below a test's folder could propagate to the parent namespace: root's namespace whose `/`
  /// is no mount point (a chroot). private_scope() then binds the folder onto itself, private.
  bool bind_scopes() const { return entered() && !in_user_namespace && !root_private; }
  bool entered() const { return error.empty() && skip.empty(); }
};

namespace detail {

inline std::string errno_text(const std::string& what) { return what + ": " + std::strerror(errno); }

inline bool write_text(const char* path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  f.close();
  return static_cast<bool>(f);
}

/// An integer sysctl under /proc/sys, or -1 where it is missing or unreadable.
inline long sysctl_value(const std::string& name) {
  std::ifstream f("/proc/sys/" + name);
  long v = -1;
  if (!(f >> v)) return -1;
  return v;
}

/// Why the kernel refuses this user a user namespace, by the sysctls that can forbid it; "" when none
/// of them does.
inline std::string user_namespaces_forbidden() {
  if (sysctl_value("kernel/unprivileged_userns_clone") == 0)
    return "unprivileged user namespaces are disabled (sysctl kernel.unprivileged_userns_clone = 0)";
  if (sysctl_value("user/max_user_namespaces") == 0)
    return "user namespaces are disabled (sysctl user.max_user_namespaces = 0)";
  if (sysctl_value("kernel/apparmor_restrict_unprivileged_userns") == 1)
    return "AppArmor restricts unprivileged user namespaces (sysctl kernel.apparmor_restrict_unprivileged_userns = 1)";
  return "";
}

inline MountNamespace enter() {
  MountNamespace ns;
  // FUSELAB_TEST_USER_NAMESPACE=1: the path of a user that is not root, taken by root too (the test of
  // the skip runs as root in a user namespace of its own)
  const char* force = std::getenv("FUSELAB_TEST_USER_NAMESPACE");
  if (::geteuid() == 0 && !(force && std::string(force) == "1")) {
    if (::unshare(CLONE_NEWNS) != 0) {
      ns.error = errno_text("unshare(CLONE_NEWNS)");
      return ns;
    }
  } else {
    const uid_t uid = ::geteuid();
    const gid_t gid = ::getegid();
    if (::unshare(CLONE_NEWUSER | CLONE_NEWNS) != 0) {
      const int e = errno;
      ns.skip = user_namespaces_forbidden();
      if (ns.skip.empty() && e == EPERM)
        // the one refusal no sysctl shows: the caller's root is not its mount namespace's (a chroot)
        ns.skip = "the kernel gives no user namespace inside a chroot (CLONE_NEWUSER: EPERM), and the test is not root";
      if (ns.skip.empty()) ns.error = std::string("unshare(CLONE_NEWUSER | CLONE_NEWNS): ") + std::strerror(e);
      return ns;
    }
    ns.in_user_namespace = true;
    // the user is root in the new user namespace: its uid and gid map to the user's own
    if (!write_text("/proc/self/setgroups", "deny") ||
        !write_text("/proc/self/uid_map", "0 " + std::to_string(uid) + " 1\n") ||
        !write_text("/proc/self/gid_map", "0 " + std::to_string(gid) + " 1\n")) {
      ns.error = errno_text("writing /proc/self/{setgroups,uid_map,gid_map}");
      return ns;
    }
  }
  // Mounts made from here on propagate nowhere. A mount namespace made in a new user namespace gets
  // its shared mounts as slaves already; as root, `/` is made private, where `/` is a mount point.
  if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) == 0) {
    ns.root_private = true;
  } else if (errno != EINVAL) {
    ns.error = errno_text("mount --make-rprivate /");
  }
  return ns;
}

}  // namespace detail

/// Enters the namespace once per process (later calls return the first call's result).
inline const MountNamespace& enter_mount_namespace() {
  static const MountNamespace ns = detail::enter();
  return ns;
}

/// The mount flags a remount of `path` must keep: in a user namespace the kernel refuses to drop
/// nosuid, nodev, noexec or the atime flags of a mount it locked.
inline unsigned long kept_mount_flags(const std::filesystem::path& path) {
  struct statvfs s {};
  if (::statvfs(path.c_str(), &s) != 0) return 0;
  unsigned long flags = 0;
  if (s.f_flag & ST_NOSUID) flags |= MS_NOSUID;
  if (s.f_flag & ST_NODEV) flags |= MS_NODEV;
  if (s.f_flag & ST_NOEXEC) flags |= MS_NOEXEC;
  if (s.f_flag & ST_NOATIME) flags |= MS_NOATIME;
  if (s.f_flag & ST_NODIRATIME) flags |= MS_NODIRATIME;
  if (s.f_flag & ST_RELATIME) flags |= MS_RELATIME;
  return flags;
}

/// Makes what is mounted below `dir` propagate nowhere, whatever `/` is: where `/` could not be made
/// private (it is no mount point, as in a chroot) and the namespace is root's, `dir` is bound onto
/// itself and that mount made private. Call unbind_scope(dir) before removing `dir`. "" when done.
inline std::string private_scope(const std::filesystem::path& dir) {
  const MountNamespace& ns = enter_mount_namespace();
  if (!ns.entered()) return ns.error.empty() ? ns.skip : ns.error;
  if (!ns.bind_scopes()) return "";
  if (::mount(dir.c_str(), dir.c_str(), nullptr, MS_BIND, nullptr) != 0)
    return detail::errno_text("bind mount of " + dir.string() + " onto itself");
  if (::mount(nullptr, dir.c_str(), nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
    return detail::errno_text("mount --make-rprivate " + dir.string());
  return "";
}

/// Undoes private_scope(dir) (nothing where it bound nothing).
inline void unbind_scope(const std::filesystem::path& dir) {
  const MountNamespace& ns = enter_mount_namespace();
  if (ns.bind_scopes()) ::umount2(dir.c_str(), MNT_DETACH);
}

}  // namespace fuselab::test
