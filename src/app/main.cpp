// fuselab: the command line. Bad input exits 2 with one line `fuselab: FILE:LINE: message`; a run
// that fails otherwise exits 1; SIGINT/SIGTERM remove half-written files and say where the run was.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <functional>
#include <iostream>
#include <utility>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "core/files.h"
#include "core/memory.h"

namespace fuselab::app {
namespace {
std::atomic<const char*> g_stage{"starting"};
constexpr int kMaxWorkers = 256;
std::atomic<int> g_workers[kMaxWorkers];
std::atomic<bool> g_quiet{false};  // a worker process: the parent reports the interruption
char g_stage_text[2][256];
std::atomic<int> g_stage_slot{0};

void on_signal(int sig) {
  for (auto& w : g_workers)
    if (const int pid = w.load(); pid > 0) ::kill(pid, sig);
  remove_registered_temp_files();
  if (g_quiet.load()) _exit(128 + sig);
  const char* stage = g_stage.load();
  const char* head = sig == SIGINT ? "fuselab: interrupted (SIGINT) while " : "fuselab: terminated (SIGTERM) while ";
  ssize_t r = ::write(2, head, std::strlen(head));
  r = ::write(2, stage, std::strlen(stage));
  r = ::write(2, "; no partial output file was left\n", 34);
  (void)r;
  _exit(128 + sig);
}
}  // namespace

void set_stage(const char* stage) {
  // copied into one of two fixed buffers, so the signal handler never reads freed memory
  const int slot = 1 - g_stage_slot.load();
  std::strncpy(g_stage_text[slot], stage, sizeof g_stage_text[slot] - 1);
  g_stage_text[slot][sizeof g_stage_text[slot] - 1] = '\0';
  g_stage.store(g_stage_text[slot]);
  g_stage_slot.store(slot);
}

void set_worker_process() { g_quiet.store(true); }

void add_worker(int pid) {
  for (auto& w : g_workers) {
    int expected = 0;
    if (w.compare_exchange_strong(expected, pid)) return;
  }
}

void clear_workers() {
  for (auto& w : g_workers) w.store(0);
}

}  // namespace fuselab::app

int main(int argc, char** argv) {
  using namespace fuselab;
  use_huge_pages_for_heap();
  std::signal(SIGINT, app::on_signal);
  std::signal(SIGTERM, app::on_signal);
  for (int i = 0; i < argc; ++i) app::command_line() += (i ? " " : "") + std::string(argv[i]);

  CLI::App cli{"FuseLab: learn how much each behavior counts from one joystick demonstration (Pioneer 3-DX, Bullet)"};
  cli.require_subcommand(1);
  app::Action action;
  app::register_drive(cli, action);
  app::register_world(cli, action);
  app::register_learn(cli, action);
  app::register_scan(cli, action);
  app::register_render(cli, action);
  app::register_demo(cli, action);
  app::register_experiment(cli, action);
  app::register_bench(cli, action);
  app::register_calibrate(cli, action);
  app::register_map(cli, action);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11 checks required arguments before it reports what it did not recognise, so a mistyped
    // command or option would be reported as a missing one: name the unrecognised word instead.
    std::string what = e.what();
    const auto subs = cli.get_subcommands();
    if (subs.empty() && argc > 1 && argv[1][0] != '-') {
      what = std::string("unknown command '") + argv[1] + "'; the commands are";
      const std::function<bool(const CLI::App*)> all = [](const CLI::App*) { return true; };
      for (const CLI::App* sub : std::as_const(cli).get_subcommands(all)) what += " " + sub->get_name();
    } else if (!subs.empty() && !subs.front()->remaining().empty()) {
      what = subs.front()->get_name() + ": unrecognised argument '" + subs.front()->remaining().front() + "'";
    }
    std::cerr << "fuselab: " << what << " (see fuselab --help)\n";
    return 2;
  }
  try {
    return action ? action() : 2;
  } catch (const app::WorkerFailed& w) {
    return w.code;
  } catch (const InputError& e) {
    std::cerr << "fuselab: " << e.what() << "\n";
    return 2;
  } catch (const RunError& e) {
    std::cerr << "fuselab: run failed: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "fuselab: run failed: " << e.what() << "\n";
    return 1;
  }
}
