// Input checks and the initial node layout of a rope (no Bullet here): validation with
// twin::InputError, link count and rest length, pinned nodes at the clamps, and the starting
// centerline (catenary or a given polyline resampled by arc length).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sim/rope_simulation.h"

namespace twin::sim::internal {

struct RopeLayout {
  int links = 0;
  double rest_length_m = 0.0;          // of one link
  std::vector<Eigen::Vector3d> nodes;  // links + 1 initial positions
  bool clamped_a = false, clamped_b = false;  // ends with a tangent (two pinned nodes)
  int first_free = 0, last_free = 0;   // the nodes that move
};

// Throws InputError for bad parameters or ends (see RopeWorld::addRope); `label` names the rope.
void validateRope(const RopeParams& params, const RopeEnd& a, const RopeEnd& b, int collider_count,
                  const std::string& label);

// Nodes, pins and rest length; `a` and `b` already validated (tangents may be unnormalised).
RopeLayout layoutRope(const RopeParams& params, const RopeEnd& a, const RopeEnd& b,
                      const std::vector<Eigen::Vector3d>& initial_centerline,
                      const Eigen::Vector3d& gravity, const std::string& label);

// `segments` + 1 points at equal arc length along a polyline (consecutive duplicates allowed).
std::vector<Eigen::Vector3d> resampleByArcLength(const std::vector<Eigen::Vector3d>& polyline,
                                                 int segments);

}  // namespace twin::sim::internal
