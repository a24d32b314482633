#include "sim/overhead_film.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/format.h"
#include "render/image.h"
#include "sim/sim_time.h"

namespace fuselab {

namespace {

// The frame cut to even sides (yuv420p needs them), dropping the last column or row.
Image even_sides(const Image& img) {
  if (img.width % 2 == 0 && img.height % 2 == 0) return img;
  Image even = img;
  even.width = img.width - img.width % 2;
  even.height = img.height - img.height % 2;
  even.rgb.resize(static_cast<std::size_t>(even.width) * even.height * 3);
  for (int y = 0; y < even.height; ++y)
    std::copy_n(img.rgb.begin() + static_cast<std::ptrdiff_t>(y) * img.width * 3, even.width * 3,
                even.rgb.begin() + static_cast<std::ptrdiff_t>(y) * even.width * 3);
  return even;
}

}  // namespace

void check_film_options(const FilmOptions& o) {
  if (!o.video.empty() && !VideoWriter::ffmpeg_available())
    throw InputError("--video", 0, "ffmpeg is not installed: install it (apt-get install ffmpeg) or drop --video");
  if (!(o.fps > 0.0 && o.fps <= 120.0)) throw InputError("--fps", 0, "must be in (0, 120]");
  check_snapshot_width(o.snapshot_width_px);
  // The width is the one asked for; the height follows from the world's shape and is cut to even.
  if (!o.video.empty() && o.snapshot_width_px % 2 != 0)
    throw InputError("--snapshot-width", 0,
                     "a video needs an even width (H.264 in yuv420p), got " + std::to_string(o.snapshot_width_px));
}

OverheadFilm::OverheadFilm(const WorldDesc& world, FilmOptions options) : o_(std::move(options)), scene_(world) {
  check_film_options(o_);
  snapshot_px_per_m_ = overhead_px_per_m_to_fit(world, o_.snapshot_width_px, 0);
  if (o_.snapshot_every_s > 0.0) std::filesystem::create_directories(o_.snapshot_dir);
}

void OverheadFilm::snapshot(Simulation& sim) {
  const Image img = overhead_snapshot_of(sim, scene_, renderer_, "t = " + format_double(sim.time_s()) + " s", snapshot_px_per_m_);
  char name[64];
  std::snprintf(name, sizeof name, "/t%08.2f.png", sim.time_s());
  write_png(o_.snapshot_dir + name, img);
}

void OverheadFilm::frame(Simulation& sim) {
  const Image img =
      even_sides(overhead_snapshot_of(sim, scene_, renderer_, "t = " + format_double(sim.time_s()) + " s", snapshot_px_per_m_));
  if (!video_) video_ = std::make_unique<VideoWriter>(o_.video, img.width, img.height, o_.fps);
  video_->write(img);
  ++next_frame_;
}

void OverheadFilm::tick(Simulation& sim) {
  if (o_.snapshot_every_s > 0.0 && sim.time_s() + kTimeTolerance_s >= next_snapshot_s_) {
    snapshot(sim);
    next_snapshot_s_ += o_.snapshot_every_s;
  }
  // frame k at k / fps (counted, not summed, so that long runs do not drift)
  if (!o_.video.empty() && sim.time_s() + kTimeTolerance_s >= static_cast<double>(next_frame_) / o_.fps) frame(sim);
}

void OverheadFilm::finish(Simulation& sim) {
  if (o_.snapshot_every_s > 0.0) snapshot(sim);
  if (!o_.video.empty()) {
    frame(sim);
    video_->close();
  }
}

}  // namespace fuselab
