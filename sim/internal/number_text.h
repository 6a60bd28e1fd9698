// Numbers in error messages and diagnostics of the sim module, independent of the C++ and C locale
// (std::to_chars, shortest round-trip form), as the project rules require.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

#include <Eigen/Core>

namespace twin::sim::internal {

inline std::string numberText(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

inline std::string pointText(const Eigen::Vector3d& p) {
  return "(" + numberText(p.x()) + ", " + numberText(p.y()) + ", " + numberText(p.z()) + ")";
}

}  // namespace twin::sim::internal
