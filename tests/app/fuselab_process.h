#pragma once
/// \file Test helpers for running the built `fuselab` binary (FUSELAB_BINARY) in a scratch folder:
/// run to completion with captured stdout/stderr, or start it in the background to signal it.
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fuselab::test {

namespace fs = std::filesystem;

/// A fresh folder under the temp dir, removed with everything in it at the end of the scope.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "fuselab_app_test_XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// The whole content of a file ("" when missing).
inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Every path below `dir`, relative to it, sorted.
inline std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

/// What a finished run gave.
struct Result {
  int exit_code = -1;  ///< -1 when it did not exit normally
  int signal = 0;      ///< the signal that ended it, if any
  std::string out, err;
};

/// A `fuselab` process running in the background (stdin /dev/null, stdout/stderr into files).
class Process {
 public:
  /// `file_size_limit` (bytes, 0: none): no file the process writes may grow past it; a write that
  /// would fails with EFBIG (RLIMIT_FSIZE, with SIGXFSZ ignored), as on a full disk.
  Process(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& capture, rlim_t file_size_limit = 0)
      : out_(capture / "stdout"), err_(capture / "stderr") {
    std::vector<std::string> argv_s = {FUSELAB_BINARY};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (auto& a : argv_s) argv.push_back(a.data());
      argv.push_back(nullptr);
      if (::chdir(cwd.c_str()) != 0) ::_exit(126);
      const int in = ::open("/dev/null", O_RDONLY);
      const int o = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in < 0 || o < 0 || e < 0) ::_exit(126);
      ::dup2(in, 0);
      ::dup2(o, 1);
      ::dup2(e, 2);
      if (file_size_limit > 0) {
        ::signal(SIGXFSZ, SIG_IGN);  // kept across exec
        const rlimit limit{file_size_limit, file_size_limit};
        if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
      }
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Process() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      int st;
      ::waitpid(pid_, &st, 0);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  /// True while the process has not exited (reaps it when it has).
  bool running() {
    if (done_) return false;
    int st;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      done_ = true;
      status_ = st;
      return false;
    }
    return true;
  }
  void send(int sig) { ::kill(pid_, sig); }
  /// Waits for the exit, at most `timeout` (then kills it: exit_code stays -1).
  Result wait(std::chrono::seconds timeout = std::chrono::seconds(300)) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (running() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!done_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status_, 0);
      done_ = true;
    }
    Result r;
    if (WIFEXITED(status_)) r.exit_code = WEXITSTATUS(status_);
    if (WIFSIGNALED(status_)) r.signal = WTERMSIG(status_);
    r.out = slurp(out_);
    r.err = slurp(err_);
    return r;
  }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  bool done_ = false;
  int status_ = 0;
};

/// Runs `fuselab ARGS...` in `cwd` to completion; stdout/stderr go through files in `capture`.
inline Result run_fuselab(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& capture,
                          std::chrono::seconds timeout = std::chrono::seconds(300)) {
  Process p(args, cwd, capture);
  return p.wait(timeout);
}

}  // namespace fuselab::test
