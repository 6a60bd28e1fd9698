#include "twin/app/cli.h"

#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "twin/app/internal/command.h"
#include "twin/core/error.h"

namespace twin::app {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

std::vector<CommandSpec> allCommands() { return {infoCommand(), convertCommand(), synthCommand(), evalCommand(), fitCommand(), cablesCommand(), segmentCommand(), buildCommand(), simulateCommand(), checkCommand(), demoCommand()}; }

void applyLogLevel(const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  spdlog::set_level(parsed);
  // Logs go to stderr so that stdout stays machine-readable (twin info --json, twin eval).
  spdlog::set_pattern("twin: %l: %v");
}

}  // namespace

int runTwin(int argc, char** argv) {
  CLI::App app{"HarnessTwin: simulation-ready digital twins of robot cells from laser scans"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "HarnessTwin 0.1.0");

  GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "No progress bars, only errors");
  app.add_option("--threads", global.threads, "Worker threads (0 = all cores)")
      ->check(CLI::Range(0, 4096));
  app.add_option("--log-level", global.log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));

  std::vector<CommandRunner> runners;
  std::vector<CLI::App*> subs;
  for (const CommandSpec& spec : allCommands()) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.description);
    subs.push_back(sub);
    runners.push_back(spec.factory(*sub, global));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  applyLogLevel(global.log_level);
  std::unique_ptr<tbb::global_control> thread_limit;
  if (global.threads > 0) {
    thread_limit = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, std::size_t(global.threads));
  }

  try {
    for (std::size_t i = 0; i < subs.size(); ++i) {
      if (subs[i]->parsed()) return runners[i]();
    }
    return kExitInternal;
  } catch (const InputError& e) {
    std::fprintf(stderr, "twin: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const InternalError& e) {
    std::fprintf(stderr, "twin: internal error: %s\n", e.what());
    return kExitInternal;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "twin: internal error: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twin: internal error: %s\n", e.what());
    return kExitInternal;
  }
}

}  // namespace twin::app
