// libFuzzer target for parseProgram (program YAML) against the hand-built 6-joint fuzzRobot();
// the cell assigns the program to robot "r1", so a `robot:` line exercises the name check. A parsed
// program's start is computed too (programStart), with and without a scan state.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "twin/core/error.h"
#include "twin/core/program.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const twin::RobotModel robot = twin::fuzz::fuzzRobot();
  try {
    const twin::Program program =
        twin::parseProgram(twin::fuzz::asString(data, size), "fuzz_program.yaml", robot, "r1");
    (void)twin::programStart(program, robot, Eigen::VectorXd());
    (void)twin::programStart(program, robot, Eigen::VectorXd::Zero(robot.dof()));
  } catch (const twin::InputError&) {
  }
  return 0;
}
