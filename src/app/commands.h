#pragma once
/// \file The `fuselab` subcommands. Each registers itself on the CLI and sets the action to run.
#include <CLI/CLI.hpp>
#include <functional>

namespace fuselab::app {

using Action = std::function<int()>;

void register_drive(CLI::App& app, Action& action);
void register_world(CLI::App& app, Action& action);
void register_learn(CLI::App& app, Action& action);
void register_scan(CLI::App& app, Action& action);
void register_render(CLI::App& app, Action& action);
void register_demo(CLI::App& app, Action& action);
void register_experiment(CLI::App& app, Action& action);  // paper, run, merge
void register_bench(CLI::App& app, Action& action);
void register_calibrate(CLI::App& app, Action& action);
void register_map(CLI::App& app, Action& action);
void register_teach(CLI::App& app, Action& action);
void register_view(CLI::App& app, Action& action);

}  // namespace fuselab::app
