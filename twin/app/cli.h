// The `twin` command: parses the command line, runs one subcommand, maps errors to exit codes
// (0 ok, 2 bad input, 3 internal error) with a one-line message on stderr.
#pragma once

namespace twin::app {

int runTwin(int argc, char** argv);

}  // namespace twin::app
