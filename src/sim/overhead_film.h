#pragma once
/// \file The overhead view of a run as it goes: PNG snapshots every `snapshot_every_s` simulated
/// seconds into a folder, and/or an H.264 MP4 (render/video_writer.h) with a frame every 1/fps
/// simulated seconds played at fps (real time), each with a last frame where the run ended.
/// `drive --snapshot-every/--video` and `demo --video` film through it.
#include <memory>
#include <string>

#include "render/renderer.h"
#include "render/video_writer.h"
#include "sim/scene_builder.h"
#include "sim/simulation.h"

namespace fuselab {

struct FilmOptions {
  double snapshot_every_s = 0.0;  ///< 0: no PNG snapshots
  std::string snapshot_dir;       ///< where the snapshots go (t%08.2f.png), made when needed
  std::string video;              ///< MP4 path; empty: no video
  double fps = 2.0;               ///< video frames per (simulated and played) second, > 0
  /// Width of the PNG snapshots and the video's frames (`--snapshot-width`; the video's cut to even sides)
  /// (unit: pixels).
  int snapshot_width_px = kDefaultSnapshotWidth_px;
};

/// The checks of OverheadFilm's constructor, for a command to make before it prepares its outputs:
/// InputError("--video", …) when a video is asked for and ffmpeg is not installed, InputError("--fps", …)
/// for a frame rate outside (0, 120], what check_snapshot_width throws for the snapshots' width.
void check_film_options(const FilmOptions& options);

class OverheadFilm {
 public:
  /// Throws what check_film_options throws.
  OverheadFilm(const WorldDesc& world, FilmOptions options);
  /// Called before each step: shoots what is due at the run's current time.
  void tick(Simulation& sim);
  /// Called once the run has ended: one last frame of each kind, and the video closed.
  void finish(Simulation& sim);
  /// Frames written to the video so far.
  int video_frames() const { return video_ ? video_->frames() : 0; }

 private:
  void snapshot(Simulation& sim);
  void frame(Simulation& sim);
  FilmOptions o_;
  Renderer renderer_;
  SimulationScene scene_;
  double snapshot_px_per_m_;
  std::unique_ptr<VideoWriter> video_;
  double next_snapshot_s_ = 0.0;
  long next_frame_ = 0;
};

}  // namespace fuselab
