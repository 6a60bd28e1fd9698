#include "twin/app/cli.h"

#include <CLI/CLI.hpp>

namespace twin::app {

int runTwin(int argc, char** argv) {
  CLI::App app{"HarnessTwin: digital twins of robot cells from laser scans"};
  CLI11_PARSE(app, argc, argv);
  return 0;
}

}  // namespace twin::app
