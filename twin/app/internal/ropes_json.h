// ropes.json, the rope states `twin simulate` writes for the interference checker and viewers
// (format in /tmp/docs_helpers/ropes_files.md, contract in docs/files.md). Deterministic bytes:
// fixed key order, shortest round-trip decimals (std::to_chars), no wall times.
#pragma once

#include <string>

#include "sim/program_ropes.h"

namespace twin::app {

struct RopesJsonHeader {
  std::string program;
  std::string robot;
  std::string program_file;
};

std::string ropesJson(const RopesJsonHeader& header, const sim::ProgramRopesResult& result);

}  // namespace twin::app
