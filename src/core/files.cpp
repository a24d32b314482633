#include "core/files.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "fuselab_commit.h"

namespace fs = std::filesystem;

namespace fuselab {
namespace {

// Fixed-size table so that the signal handler can walk it without allocating or locking.
constexpr int kMaxTemps = 64;
std::atomic<const char*> g_temps[kMaxTemps];
std::mutex g_temps_mutex;

}  // namespace

void register_temp_file(const fs::path& p) {
  std::lock_guard<std::mutex> lock(g_temps_mutex);
  char* copy = strdup(p.c_str());
  for (auto& slot : g_temps) {
    const char* expected = nullptr;
    if (slot.compare_exchange_strong(expected, copy)) return;
  }
  std::free(copy);  // table full: the file is still written atomically, only not cleaned on a signal
}

void unregister_temp_file(const fs::path& p) {
  std::lock_guard<std::mutex> lock(g_temps_mutex);
  for (auto& slot : g_temps) {
    const char* s = slot.load();
    if (s && p == s) {
      slot.store(nullptr);
      std::free(const_cast<char*>(s));
      return;
    }
  }
}

void remove_registered_temp_files() noexcept {
  for (auto& slot : g_temps) {
    const char* s = slot.load();
    if (s) ::unlink(s);
  }
}

namespace {
std::string temp_suffix(int pid) { return ".tmp." + std::to_string(pid); }
}  // namespace

namespace {
// Removes every file below `dir` whose name `stale` accepts.
template <class Pred>
void remove_files_below(const fs::path& dir, Pred stale_name) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (stale_name(it->path().filename().string())) stale.push_back(it->path());
  for (const auto& f : stale) fs::remove(f, ec);
}
}  // namespace

void remove_temp_files_of(const fs::path& dir, int pid) {
  const std::string suffix = temp_suffix(pid);
  remove_files_below(dir, [&](const std::string& name) {
    return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  });
}

void remove_temp_files(const fs::path& dir) {
  remove_files_below(dir, [](const std::string& name) {
    const auto at = name.rfind(".tmp.");
    return at != std::string::npos && at + 5 < name.size() && name.find_first_not_of("0123456789", at + 5) == std::string::npos;
  });
}

void copy_file_atomic(const fs::path& from, const fs::path& to) { write_file_atomic(to, read_file(from)); }

void write_file_atomic(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.string() + temp_suffix(::getpid());
  register_temp_file(tmp);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) out.write(content.data(), static_cast<std::streamsize>(content.size()));
    if (out) out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      unregister_temp_file(tmp);
      throw RunError("cannot write " + path.string() + ": " + std::strerror(errno));
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  unregister_temp_file(tmp);
  if (ec) {
    fs::remove(tmp, ec);
    throw RunError("cannot rename into " + path.string() + ": " + ec.message());
  }
}

std::string read_file(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path.string(), 0, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot read file (missing or unreadable)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void prepare_output_dir(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError("--out", 0, dir.string() + " exists and is not a folder");
    if (!fs::is_empty(dir, ec)) {
      if (!force) throw InputError("--out", 0, dir.string() + " is not empty (use --force to replace its contents)");
      for (const auto& e : fs::directory_iterator(dir)) fs::remove_all(e.path(), ec);
    }
  } else {
    fs::create_directories(dir, ec);
    // A full or read-only file system is the machine's state, not a wrong argument: a run failure.
    if (ec == std::errc::read_only_file_system || ec == std::errc::no_space_on_device || ec == std::errc::io_error)
      throw RunError("cannot create " + dir.string() + ": " + ec.message());
    if (ec) throw InputError("--out", 0, "cannot create " + dir.string() + ": " + ec.message());
  }
}

fs::path data_dir() {
  if (const char* env = std::getenv("FUSELAB_DATA_DIR"); env && *env) return env;
  // Installed: PREFIX/bin/fuselab → PREFIX/share/fuselab.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / FUSELAB_INSTALL_DATA_DIR;
    if (fs::exists(installed / "models", ec)) return installed;
  }
  return FUSELAB_SOURCE_DATA_DIR;
}

fs::path resolve_data_path(const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  if (p.is_absolute() || fs::exists(p, ec)) return p;
  const fs::path d = data_dir() / p;
  if (fs::exists(d, ec)) return d;
  return p;
}

std::string fuselab_version() { return FUSELAB_VERSION; }

std::string fuselab_commit() { return FUSELAB_COMMIT; }

}  // namespace fuselab
