// libFuzzer target for parseTrajectoryCsv against the hand-built 6-joint fuzzRobot(), with the
// default checks (limits and velocities) on.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "twin/core/error.h"
#include "twin/core/trajectory_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const twin::RobotModel robot = twin::fuzz::fuzzRobot();
  try {
    (void)twin::parseTrajectoryCsv(twin::fuzz::asString(data, size), "fuzz_trajectory.csv", robot);
  } catch (const twin::InputError&) {
  }
  return 0;
}
