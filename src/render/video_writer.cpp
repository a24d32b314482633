#include "render/video_writer.h"

#include <pthread.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace fuselab {
namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// SIGPIPE blocked in this thread while it lives: an ffmpeg that died (on a full disk, say) makes a write
// to its pipe fail with EPIPE instead of killing FuseLab; a signal left pending is taken back.
class SigpipeBlocked {
 public:
  SigpipeBlocked() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
  }
  ~SigpipeBlocked() {
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SigpipeBlocked(const SigpipeBlocked&) = delete;
  SigpipeBlocked& operator=(const SigpipeBlocked&) = delete;

 private:
  sigset_t pipe_, old_;
};

}  // namespace

bool VideoWriter::ffmpeg_available() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::string f = dir + "/ffmpeg";
    if (::access(f.c_str(), X_OK) == 0) return true;
  }
  return false;
}

VideoWriter::VideoWriter(const std::filesystem::path& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  if (!ffmpeg_available())
    throw InputError("--video", 0, "ffmpeg is not installed (not found on PATH); install it or leave out --video");
  check_image_size(width, height, "--video");
  if (width % 2 || height % 2)
    throw InputError("--video", 0, "video frames need even sides, got " + std::to_string(width) + "x" + std::to_string(height));
  if (!(fps > 0.0)) throw InputError("--video", 0, "frame rate must be positive");
  tmp_ = path.string() + ".tmp." + std::to_string(::getpid()) + ".mp4";
  // ffmpeg's own messages go to a log in the temporary folder (not beside the video, whose disk may be
  // the one that is full); its first line becomes part of FuseLab's one line when it fails.
  log_ = std::filesystem::temp_directory_path() /
         ("fuselab-ffmpeg-" + std::to_string(::getpid()) + "-" + std::to_string(reinterpret_cast<std::uintptr_t>(this)) + ".log");
  const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " + std::to_string(width) + "x" +
                          std::to_string(height) + " -r " + std::to_string(fps) +
                          " -i - -an -c:v libx264 -pix_fmt yuv420p " + shell_quote(tmp_.string()) + " 2>" +
                          shell_quote(log_.string());
  pipe_ = ::popen(cmd.c_str(), "w");
  if (!pipe_) throw RunError("cannot start ffmpeg");
}

VideoWriter::~VideoWriter() {
  try {
    close();
  } catch (...) {
  }
}

void VideoWriter::write(const Image& frame) {
  if (!pipe_) throw RunError("video writer is closed");
  if (frame.width != width_ || frame.height != height_)
    throw InputError("--video", 0, "frame size " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                                       " differs from the video's " + std::to_string(width_) + "x" + std::to_string(height_));
  bool written;
  {
    const SigpipeBlocked blocked;
    written = std::fwrite(frame.rgb.data(), 1, frame.rgb.size(), pipe_) == frame.rgb.size() && std::fflush(pipe_) == 0;
  }
  if (!written) {
    close();  // throws with ffmpeg's own reason when it failed
    throw RunError("ffmpeg stopped accepting frames for " + path_.string());
  }
  ++frames_;
}

void VideoWriter::close() {
  if (!pipe_) return;
  int status;
  {
    const SigpipeBlocked blocked;  // pclose flushes what is buffered
    status = ::pclose(pipe_);
  }
  pipe_ = nullptr;
  std::error_code ec;
  std::string first;  // ffmpeg's first message: the cause (later ones tell what it could then not do)
  {
    std::ifstream log(log_);
    for (std::string line; first.empty() && std::getline(log, line);) first = line;
  }
  std::filesystem::remove(log_, ec);
  if (status != 0) {
    std::filesystem::remove(tmp_, ec);
    throw RunError("ffmpeg failed writing " + path_.string() + (first.empty() ? "" : ": " + first));
  }
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw RunError("cannot move the video into place: " + path_.string());
}

}  // namespace fuselab
