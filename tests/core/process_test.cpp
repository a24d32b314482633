// How a failure becomes an exit code and one line, the stage a signal reports, and the signal handler
// itself (in a forked child): it removes registered temporaries, names the stage, exits 128 + sig.
#include "core/process.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <functional>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/files.h"

namespace fuselab {
namespace {

FailureReport report_of(const std::function<void()>& f) {
  try {
    f();
  } catch (...) {
    return report_failure(std::current_exception());
  }
  ADD_FAILURE() << "no exception";
  return {};
}

TEST(ReportFailure, BadInputExitsTwoWithFileAndLine) {
  const FailureReport r = report_of([] { throw InputError("worlds/a.sdf", 12, "no model named 'x'"); });
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.line, "fuselab: worlds/a.sdf:12: no model named 'x'");
}

TEST(ReportFailure, BadInputWithoutALineNamesTheFlag) {
  const FailureReport r = report_of([] { throw InputError("--jobs", 0, "must be between 1 and 256"); });
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.line, "fuselab: --jobs: must be between 1 and 256");
}

TEST(ReportFailure, AnyOtherFailureExitsOneAsARunFailure) {
  EXPECT_EQ(report_of([] { throw RunError("the state is not finite"); }).line, "fuselab: run failed: the state is not finite");
  EXPECT_EQ(report_of([] { throw RunError("x"); }).code, 1);
  EXPECT_EQ(report_of([] { throw std::out_of_range("vector"); }).line, "fuselab: run failed: vector");
  const FailureReport odd = report_of([] { throw 42; });
  EXPECT_EQ(odd.code, 1);
  EXPECT_EQ(odd.line, "fuselab: run failed: unknown error");
}

TEST(Stage, IsCopiedSoATemporaryMayGo) {
  {
    std::string s = "running scenario1";
    set_stage(s.c_str());
    s.assign(s.size(), 'x');
  }
  EXPECT_STREQ(current_stage(), "running scenario1");
  set_stage(std::string(300, 'a').c_str());  // longer than the buffer: cut, still terminated
  EXPECT_EQ(std::string(current_stage()), std::string(255, 'a'));
}

// Forks a child that installs the handlers, registers `temp`, sets a stage and raises `sig`.
struct ChildEnd {
  int status = 0;
  std::string err;
};
ChildEnd signal_child(int sig, const std::filesystem::path& temp, bool worker) {
  int fd[2];
  EXPECT_EQ(::pipe(fd), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fd[1], 2);
    ::close(fd[0]);
    install_signal_handlers();
    if (worker) set_worker_process();
    std::ofstream(temp) << "half";
    register_temp_file(temp);
    set_stage("writing table1.json");
    ::raise(sig);
    ::_exit(0);  // not reached
  }
  ::close(fd[1]);
  ChildEnd end;
  char buf[512];
  ssize_t n;
  while ((n = ::read(fd[0], buf, sizeof buf)) > 0) end.err.append(buf, static_cast<std::size_t>(n));
  ::close(fd[0]);
  ::waitpid(pid, &end.status, 0);
  return end;
}

TEST(SignalHandler, RemovesTemporariesNamesTheStageAndExits128PlusSignal) {
  const auto temp = std::filesystem::temp_directory_path() / ("fuselab_process_test_" + std::to_string(::getpid()) + ".tmp");
  const ChildEnd t = signal_child(SIGTERM, temp, false);
  ASSERT_TRUE(WIFEXITED(t.status));
  EXPECT_EQ(WEXITSTATUS(t.status), 128 + SIGTERM);
  EXPECT_EQ(t.err, "fuselab: terminated (SIGTERM) while writing table1.json; no partial output file was left\n");
  EXPECT_FALSE(std::filesystem::exists(temp));

  const ChildEnd i = signal_child(SIGINT, temp, false);
  EXPECT_EQ(WEXITSTATUS(i.status), 128 + SIGINT);
  EXPECT_EQ(i.err, "fuselab: interrupted (SIGINT) while writing table1.json; no partial output file was left\n");
}

TEST(SignalHandler, AWorkerProcessExitsSilently) {
  const auto temp = std::filesystem::temp_directory_path() / ("fuselab_process_test_w" + std::to_string(::getpid()) + ".tmp");
  const ChildEnd w = signal_child(SIGTERM, temp, true);
  ASSERT_TRUE(WIFEXITED(w.status));
  EXPECT_EQ(WEXITSTATUS(w.status), 128 + SIGTERM);
  EXPECT_EQ(w.err, "");
  EXPECT_FALSE(std::filesystem::exists(temp));
}

}  // namespace
}  // namespace fuselab
