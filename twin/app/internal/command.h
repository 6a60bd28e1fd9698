// How subcommands plug into the `twin` command. Internal to twin/app (CLI11 types are allowed here).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace twin::app {

struct GlobalOptions {
  bool quiet = false;
  int threads = 0;  // 0 = all cores
  std::string log_level = "warn";
};

// A subcommand registers its options on `sub` and returns the function that runs it. The function
// returns the exit status (0 ok); bad input is thrown as InputError.
using CommandRunner = std::function<int()>;
using CommandFactory = std::function<CommandRunner(CLI::App& sub, const GlobalOptions& global)>;

struct CommandSpec {
  std::string name;
  std::string description;
  CommandFactory factory;
};

// Each command_*.cpp defines one of these.
CommandSpec infoCommand();
CommandSpec convertCommand();
CommandSpec synthCommand();
CommandSpec evalCommand();
CommandSpec fitCommand();
CommandSpec cablesCommand();
CommandSpec segmentCommand();
CommandSpec buildCommand();
CommandSpec simulateCommand();
CommandSpec checkCommand();
CommandSpec demoCommand();

}  // namespace twin::app
