// Points of the "after" scan that the "before" scan does not explain: the cable candidates of
// cable-description-before-after Sec. 4, eqs. 1-3. With the after cloud moved into the before frame
// (P'_after = T q_j, eq. 1), a point is a candidate when its nearest before point lies farther
// than theta (eq. 2); the candidates form P_cables (eq. 3).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace twin {

struct CableDifferenceParams {
  // theta (m). Two noisy depth samples of the same surface differ by up to about 3 sqrt(2) sigma
  // along the normal plus half the point spacing: 1.2 mm for a D405-like camera 0.2 m above the
  // board (sigma_z 0.26 mm there, about 0.5 mm spacing after merging the stations). It keeps the
  // upper half of a 1.15 mm cable, whose top stands 2.3 mm above the board.
  double theta_m = 0.0012;
  // ... and when some before point lies within this distance (m; 0: no limit). Farther, the before
  // scan did not look there - the after cameras, moved a little, see past the edge of the before
  // coverage - and nothing tells a cable from the rest. A cable lying on the board always has the
  // board a few millimetres away; raise it (or 0) for harnesses hanging in free space.
  double coverage_m = 0.015;
};

struct CableDifferenceResult {
  std::vector<std::size_t> candidates;  // indices into the after cloud, ascending
  std::size_t uncovered = 0;            // after points with no before point within coverage_m
  double theta_m = 0.0;
  std::size_t after_points = 0;
  double seconds = 0.0;
};

// `after_in_before` is P'_after (already moved by the registration). Throws std::invalid_argument
// for theta <= 0.
CableDifferenceResult cableDifference(const std::vector<Eigen::Vector3f>& before,
                                      const std::vector<Eigen::Vector3f>& after_in_before,
                                      const CableDifferenceParams& params = {});

}  // namespace twin
