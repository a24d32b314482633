// fuselab: the command line. Bad input exits 2 with one line `fuselab: FILE:LINE: message`; a run
// that fails otherwise exits 1; SIGINT/SIGTERM remove half-written files and say where the run was.
#include <functional>
#include <iostream>
#include <utility>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "core/process.h"
#include "core/memory.h"

int main(int argc, char** argv) {
  using namespace fuselab;
  use_huge_pages_for_heap();
  install_signal_handlers();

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
  app::register_teach(cli, action);
  app::register_view(cli, action);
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
  } catch (const ReportedFailure& f) {
    return f.code;
  } catch (...) {
    const FailureReport r = report_failure(std::current_exception());
    std::cerr << r.line << "\n";
    return r.code;
  }
}
