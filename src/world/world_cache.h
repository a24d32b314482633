#pragma once
/// \file Parsed SDF worlds kept on disk between runs, so that a run whose world has not changed skips
/// libsdformat (docs/performance.md, "Start-up"; the cache's rules in docs/formats.md, "The world
/// cache").
///
/// Correct by construction: an entry holds the world file's path and whole text, the identity of the
/// code that parsed it (FuseLab's version and the build ids of every object loaded in the process,
/// libsdformat's among them), and how each mesh URI resolved. It is served only when all of these are
/// the same now, the mesh URIs resolving again to the same files; a world that followed an <include>
/// is never kept. The world itself is stored bit for bit (world_codec.h), so a hit gives the very
/// WorldDesc the parse would.
///
/// Never in the way: a missing, full, read-only or corrupt cache costs a parse, never a failed run.
/// Entries are written whole (a temporary renamed into place), so concurrent writers (--jobs, sweeps)
/// each leave a complete entry; a corrupt entry is ignored and rewritten by the parse that follows.
/// The folder is bounded in size: after each write the least recently used entries are removed.
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>

#include "world/sdf_loader.h"
#include "world/world_desc.h"

namespace fuselab {

struct WorldCacheSettings {
  bool enabled = true;
  std::filesystem::path dir;            ///< holds the entries (created when missing)
  std::uint64_t max_bytes = 64u << 20;  ///< the entries' total size after a write
  std::string identity;                 ///< the code's identity; entries of another identity are not served
};

/// The settings from the environment: $XDG_CACHE_HOME/fuselab/worlds (default ~/.cache/fuselab/worlds),
/// off when FUSELAB_NO_CACHE is set and not "0", when no folder can be named, or when the code has no
/// identity (no build ids); the bound from FUSELAB_CACHE_MAX_BYTES when set.
WorldCacheSettings world_cache_settings_from_environment();

/// FuseLab's version and the GNU build id of every object loaded in this process, or "" when the
/// executable has none.
std::string code_identity();

class WorldCache {
 public:
  explicit WorldCache(WorldCacheSettings settings);

  /// The world parsed from `text` at `path` when an entry holds it and still holds for it.
  std::optional<WorldDesc> lookup(const std::string& path, const std::string& text);
  /// Keeps `world`, parsed from `text` at `path` with `inputs`; nothing when inputs are incomplete
  /// or anything fails.
  void store(const std::string& path, const std::string& text, const WorldDesc& world, const SdfInputs& inputs);

  /// The entry file for `path` and `text` (whether or not it exists).
  std::filesystem::path entry_path(const std::string& path, const std::string& text) const;

  struct Stats {
    int hits = 0, misses = 0, stores = 0, corrupt = 0, evicted = 0;
  };
  Stats stats() const;
  const WorldCacheSettings& settings() const { return settings_; }
  void set_enabled(bool on);
  /// New settings from here on (the counts start again): lets a test point the process's cache elsewhere.
  void reconfigure(WorldCacheSettings settings);

 private:
  void evict(const std::filesystem::path& keep);
  WorldCacheSettings settings_;
  mutable std::mutex mutex_;
  Stats stats_;
};

/// The process's cache, from the environment at first use (load_sdf_world uses it).
WorldCache& world_cache();
/// Turns the process's cache off (`--no-cache`), here and in the processes it starts
/// (FUSELAB_NO_CACHE=1 in the environment).
void disable_world_cache();

}  // namespace fuselab
