#pragma once
/// \file Parsing several SDF worlds at once, in two processes, ahead of the load_sdf_world calls that
/// will ask for them. libsdformat takes 45-60 ms a world and one process can parse only one at a
/// time (its console is process-wide), so a run of two experiments with --jobs 2 parses its two
/// worlds side by side instead of one after the other (docs/performance.md).
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "world/world_desc.h"

namespace fuselab {

/// While one is alive, load_sdf_world takes the worlds it holds instead of parsing their files again.
///
/// A helper process, forked by the constructor, parses every path but the last; parse_here() parses
/// the last one in this process, while the helper works. A world is taken only when its file still
/// holds the text that was parsed. A world that could not be parsed, or that the helper could not
/// deliver (it died, say), is not held: load_sdf_world then parses it itself and reports its errors
/// exactly as without a prefetch, at the moment it would have. The worlds are the same values either
/// way: the helper hands them over bit for bit (world_codec.h).
class WorldPrefetch {
 public:
  /// `paths` as load_sdf_world will be given them; repeats are parsed once, and the worlds the cache
  /// holds (world_cache.h) are taken from it instead. With fewer than two distinct paths left to
  /// parse there is nothing to share and no helper is started. The helper keeps what it parses in the
  /// cache, as load_sdf_world does.
  explicit WorldPrefetch(const std::vector<std::string>& paths);
  ~WorldPrefetch();  ///< ends the helper if it is still running, and reaps it
  WorldPrefetch(const WorldPrefetch&) = delete;
  WorldPrefetch& operator=(const WorldPrefetch&) = delete;

  /// Parses this process's share (the last path). Never throws: a world that fails is left to
  /// load_sdf_world.
  void parse_here();

  /// The world parsed from `text` at `path`, when held; waits for the helper when it is its.
  std::optional<WorldDesc> take(const std::string& path, const std::string& text);

  /// The active prefetch, or nullptr.
  static WorldPrefetch* active();

  bool helper_started() const { return started_; }
  pid_t helper_pid() const { return helper_; }  ///< -1 when none is running

 private:
  struct Held {
    std::string path, text;
    WorldDesc world;
  };
  void collect_helper();
  std::vector<std::string> helper_paths_, own_paths_;
  std::vector<Held> held_;
  pid_t helper_ = -1;
  int fd_ = -1;  ///< read end of the helper's pipe
  bool collected_ = false, started_ = false;
};

}  // namespace fuselab
