#include "world/world_cache.h"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "core/files.h"
#include "core/hash.h"
#include "world/world_codec.h"

namespace fuselab {
namespace fs = std::filesystem;

namespace {

constexpr const char* kMagic = "fuselab world cache 1\n";
constexpr const char* kSuffix = ".world";

// ---------------------------------------------------------------------------------------------
// The code's identity: the GNU build id (a hash the linker writes of each object's contents) of
// every object loaded, so that any change of FuseLab's code or of a library it runs with gives
// entries of its own.

struct IdentityScan {
  std::vector<std::string> ids;
  const void* own_address = nullptr;
  bool own_has_id = false;
};

std::string hex_of(const unsigned char* p, std::size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += d[p[i] >> 4];
    s += d[p[i] & 0xF];
  }
  return s;
}

int scan_object(dl_phdr_info* info, std::size_t, void* data) {
  auto* scan = static_cast<IdentityScan*>(data);
  std::string id;
  bool holds_own = false;
  const auto own = reinterpret_cast<ElfW(Addr)>(scan->own_address);
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    const ElfW(Addr) start = info->dlpi_addr + ph.p_vaddr;
    if (ph.p_type == PT_LOAD && own >= start && own < start + ph.p_memsz) holds_own = true;
    if (ph.p_type != PT_NOTE || !id.empty()) continue;
    const auto* p = reinterpret_cast<const unsigned char*>(start);
    const unsigned char* end = p + ph.p_memsz;
    while (p + sizeof(ElfW(Nhdr)) <= end) {
      ElfW(Nhdr) nh;
      std::memcpy(&nh, p, sizeof nh);
      const unsigned char* name = p + sizeof nh;
      const unsigned char* desc = name + ((nh.n_namesz + 3) & ~3u);
      const unsigned char* next = desc + ((nh.n_descsz + 3) & ~3u);
      if (next > end) break;
      if (nh.n_type == NT_GNU_BUILD_ID && nh.n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0) {
        id = hex_of(desc, nh.n_descsz);
        break;
      }
      p = next;
    }
  }
  if (!id.empty()) scan->ids.push_back(id);
  if (holds_own && !id.empty()) scan->own_has_id = true;
  return 0;
}

// ---------------------------------------------------------------------------------------------
// An entry: the magic line, then framed strings (world_codec.h) — identity, path, text, the number
// of mesh URIs and each URI with its resolved path, the encoded world — then the FNV-1a hash of
// everything before it, as 16 hex digits.

std::string encode_entry(const std::string& identity, const std::string& path, const std::string& text,
                         const WorldDesc& world, const SdfInputs& inputs) {
  std::string out = kMagic;
  append_framed(out, identity);
  append_framed(out, path);
  append_framed(out, text);
  append_framed(out, std::to_string(inputs.mesh_uris.size()));
  for (const auto& [uri, resolved] : inputs.mesh_uris) {
    append_framed(out, uri);
    append_framed(out, resolved);
  }
  append_framed(out, encode_world(world));
  Hasher h;
  h.add(out);
  return out + h.hex();
}

struct Entry {
  std::string identity, path, text, world;
  std::vector<std::pair<std::string, std::string>> mesh_uris;
};

/// False when `bytes` are not a whole, intact entry.
bool decode_entry(const std::string& bytes, Entry& e) {
  const std::size_t magic = std::strlen(kMagic);
  if (bytes.size() < magic + 16 || bytes.compare(0, magic, kMagic) != 0) return false;
  const std::size_t body = bytes.size() - 16;
  Hasher h;
  h.add(std::string_view(bytes).substr(0, body));
  if (bytes.compare(body, 16, h.hex()) != 0) return false;
  const std::string in = bytes.substr(0, body);
  std::size_t at = magic;
  std::string count;
  if (!read_framed(in, at, e.identity) || !read_framed(in, at, e.path) || !read_framed(in, at, e.text) ||
      !read_framed(in, at, count))
    return false;
  char* stop = nullptr;
  const unsigned long n = std::strtoul(count.c_str(), &stop, 10);
  if (count.empty() || *stop != '\0' || n > in.size()) return false;
  for (unsigned long i = 0; i < n; ++i) {
    std::string uri, resolved;
    if (!read_framed(in, at, uri) || !read_framed(in, at, resolved)) return false;
    e.mesh_uris.emplace_back(std::move(uri), std::move(resolved));
  }
  return read_framed(in, at, e.world) && at == in.size();
}

bool read_whole(const fs::path& p, std::string& out) {
  std::ifstream f(p, std::ios::binary);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) return false;
  out = ss.str();
  return true;
}

std::atomic<unsigned> g_temp_counter{0};

}  // namespace

std::string code_identity() {
  IdentityScan scan;
  scan.own_address = reinterpret_cast<const void*>(&code_identity);
  dl_iterate_phdr(scan_object, &scan);
  if (!scan.own_has_id) return "";
  std::sort(scan.ids.begin(), scan.ids.end());  // the set of objects, whatever order they were loaded in
  std::string out = "fuselab " + fuselab_version();
  for (const auto& id : scan.ids) out += " " + id;
  return out;
}

WorldCacheSettings world_cache_settings_from_environment() {
  WorldCacheSettings s;
  const char* off = std::getenv("FUSELAB_NO_CACHE");
  if (off && *off && std::strcmp(off, "0") != 0) s.enabled = false;
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  // The XDG base-directory rules: a relative XDG_CACHE_HOME is ignored.
  if (xdg && *xdg == '/')
    s.dir = fs::path(xdg) / "fuselab" / "worlds";
  else if (home && *home == '/')
    s.dir = fs::path(home) / ".cache" / "fuselab" / "worlds";
  else
    s.enabled = false;
  if (const char* max = std::getenv("FUSELAB_CACHE_MAX_BYTES"); max && *max) {
    char* stop = nullptr;
    const unsigned long long v = std::strtoull(max, &stop, 10);
    if (*stop == '\0') s.max_bytes = v;
  }
  if (s.enabled) s.identity = code_identity();
  if (s.identity.empty()) s.enabled = false;
  return s;
}

WorldCache::WorldCache(WorldCacheSettings settings) : settings_(std::move(settings)) {}

void WorldCache::set_enabled(bool on) {
  std::lock_guard<std::mutex> lock(mutex_);
  settings_.enabled = on && !settings_.identity.empty() && !settings_.dir.empty();
}

void WorldCache::reconfigure(WorldCacheSettings settings) {
  std::lock_guard<std::mutex> lock(mutex_);
  settings_ = std::move(settings);
  stats_ = Stats{};
}

WorldCache::Stats WorldCache::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

fs::path WorldCache::entry_path(const std::string& path, const std::string& text) const {
  Hasher h;
  h.add(settings_.identity);
  h.add_u64(path.size());
  h.add(path);
  h.add(text);
  return settings_.dir / (h.hex() + kSuffix);
}

std::optional<WorldDesc> WorldCache::lookup(const std::string& path, const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!settings_.enabled) return std::nullopt;
  const fs::path file = entry_path(path, text);
  std::string bytes;
  if (!read_whole(file, bytes)) {
    ++stats_.misses;
    return std::nullopt;
  }
  Entry e;
  if (!decode_entry(bytes, e)) {
    ++stats_.corrupt;
    ++stats_.misses;
    return std::nullopt;
  }
  // A different world under the same name (the key's hash collided), or the meshes moved: a miss.
  bool same = e.identity == settings_.identity && e.path == path && e.text == text;
  for (std::size_t i = 0; same && i < e.mesh_uris.size(); ++i)
    same = resolve_sdf_uri(e.mesh_uris[i].first, path) == e.mesh_uris[i].second;
  if (!same) {
    ++stats_.misses;
    return std::nullopt;
  }
  try {
    WorldDesc w = decode_world(e.world);
    if (w.file != path) throw std::runtime_error("another file");
    ++stats_.hits;
    ::utimensat(AT_FDCWD, file.c_str(), nullptr, 0);  // recently used: the last to be evicted
    return w;
  } catch (const std::exception&) {
    ++stats_.corrupt;
    ++stats_.misses;
    return std::nullopt;
  }
}

void WorldCache::store(const std::string& path, const std::string& text, const WorldDesc& world,
                       const SdfInputs& inputs) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!settings_.enabled || !inputs.complete) return;
  const fs::path file = entry_path(path, text);
  // A temporary of this process and thread alone, renamed over the entry once whole; anything that
  // fails leaves no entry and no temporary behind.
  const fs::path tmp = settings_.dir / ("." + file.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                                        std::to_string(g_temp_counter.fetch_add(1)));
  const std::string bytes = encode_entry(settings_.identity, path, text, world, inputs);
  std::error_code ec;
  fs::create_directories(settings_.dir, ec);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return;
  bool ok = true;
  std::size_t at = 0;
  while (ok && at < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + at, bytes.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ok = false;
    else at += static_cast<std::size_t>(n);
  }
  ok = (::close(fd) == 0) && ok;
  if (!ok || ::rename(tmp.c_str(), file.c_str()) != 0) {
    ::unlink(tmp.c_str());
    return;
  }
  ++stats_.stores;
  evict(file);
}

void WorldCache::evict(const fs::path& keep) {
  struct Item {
    fs::path path;
    std::uint64_t size;
    struct timespec mtime;
  };
  std::vector<Item> items;
  std::uint64_t total = 0;
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(settings_.dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    // a temporary an hour old is a killed writer's (a write takes milliseconds): removed
    std::error_code age_ec;
    if (name[0] == '.' && name.find(".tmp.") != std::string::npos &&
        now - fs::last_write_time(it->path(), age_ec) > std::chrono::hours(1) && !age_ec)
      ::unlink(it->path().c_str());
    if (name.size() <= std::strlen(kSuffix) || name[0] == '.' ||
        name.compare(name.size() - std::strlen(kSuffix), std::string::npos, kSuffix) != 0)
      continue;
    struct stat st;
    if (::stat(it->path().c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    items.push_back({it->path(), static_cast<std::uint64_t>(st.st_size), st.st_mtim});
    total += static_cast<std::uint64_t>(st.st_size);
  }
  if (total <= settings_.max_bytes) return;
  // Oldest use first; the entry just written last of all, and by name where times tie.
  std::sort(items.begin(), items.end(), [&](const Item& a, const Item& b) {
    if ((a.path == keep) != (b.path == keep)) return b.path == keep;
    if (a.mtime.tv_sec != b.mtime.tv_sec) return a.mtime.tv_sec < b.mtime.tv_sec;
    if (a.mtime.tv_nsec != b.mtime.tv_nsec) return a.mtime.tv_nsec < b.mtime.tv_nsec;
    return a.path < b.path;
  });
  for (const Item& item : items) {
    if (total <= settings_.max_bytes) break;
    if (::unlink(item.path.c_str()) == 0) {
      total -= item.size;
      ++stats_.evicted;
    } else if (errno == ENOENT) {  // another process evicted it
      total -= item.size;
    }
  }
}

WorldCache& world_cache() {
  static WorldCache cache(world_cache_settings_from_environment());
  return cache;
}

void disable_world_cache() {
  ::setenv("FUSELAB_NO_CACHE", "1", 1);
  world_cache().set_enabled(false);
}

}  // namespace fuselab
