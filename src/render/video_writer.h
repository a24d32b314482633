#pragma once
/// \file MP4 output: raw RGB frames piped to `ffmpeg` (libx264, yuv420p) when it is on PATH.
#include <cstdio>
#include <filesystem>
#include <string>

#include "render/image.h"

namespace fuselab {

class VideoWriter {
 public:
  /// Starts ffmpeg writing `path` (through a temporary name, renamed by close()). Throws
  /// InputError("--video", 0, "ffmpeg is not installed …") when ffmpeg is not on PATH, and InputError for
  /// an unsupported size (1..4096, even sides for yuv420p) or a frame rate ≤ 0.
  VideoWriter(const std::filesystem::path& path, int width, int height, double fps);
  /// Closes (errors swallowed: call close() to see them).
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends one frame; InputError when its size differs from the writer's, RunError when ffmpeg stopped.
  void write(const Image& frame);
  /// Waits for ffmpeg and moves the file into place; RunError when ffmpeg failed.
  void close();
  int frames() const { return frames_; }

  /// True when an executable `ffmpeg` is in a PATH folder.
  static bool ffmpeg_available();

 private:
  std::filesystem::path path_, tmp_, log_;  // the video, its temporary name, ffmpeg's messages
  int width_, height_;
  int frames_ = 0;
  std::FILE* pipe_ = nullptr;
};

}  // namespace fuselab
