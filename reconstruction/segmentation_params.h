// Parameters of harness segmentation (harness-reconstruction-from-tls, Sec. 4), read from the cell
// YAML under `stages: segmentation: {...}` with the field names below as keys.
//
// The paper's thresholds (Table 5) were chosen from the typical harness diameter (30-100 mm) and
// the scan density (Sec. 7.4). Here every threshold left at 0 is derived the same way, from
// harness_diameter_min_m / harness_diameter_max_m and from what the scan itself shows: its range
// noise (estimated per station from the points on the links) and its point spacing (estimated per
// station from the scan grid, or from nearest neighbours in an unstructured cloud). The values
// used are reported in SegmentationDiagnostics.
#pragma once

#include <cstdint>

#include "twin/core/cell_config.h"

namespace twin {

struct SegmentationParams {
  // Industrial harnesses are about 30-100 mm thick (Sec. 7.4); the derived thresholds follow.
  double harness_diameter_min_m = 0.03;
  double harness_diameter_max_m = 0.10;

  // Sec. 4.1: points farther than this from every posed link surface are unrelated to the robot's
  // harnesses (m). A dynamic harness hangs at most about its slack from the links.
  double max_link_distance_m = 0.6;

  // Link points (Sec. 3 removes everything within 3 cm of a link; a harness lying ON its link
  // would lose its lower part that way, so the stage looks closer). A point is on a link when it is
  // within link_distance_sigmas noise sigmas of the surface (and never beyond link_distance_max_m)
  // and the median height of its neighbourhood above the surface is below link_height_sigmas
  // sigmas: range noise scatters single link points, a harness surface rises as a whole.
  double link_distance_sigmas = 5.0;
  double link_distance_max_m = 0.03;
  double link_height_sigmas = 1.5;
  double noise_sigma_m = 0.0;         // 0: estimated per station (MAD of link point distances)
  double height_radius_m = 0.0;       // neighbourhood of the median height; 0: d_min / 2

  // Neighbour graph (connected components): grid neighbours join when closer than
  // edge_spacing_factor point spacings (a surface seen at up to ~75 degrees) plus 3 sigma.
  double edge_spacing_factor = 4.0;
  // Pieces that touch no link but come within this of another piece join it (a harness cut by an
  // occluder, or seen by several stations); 0: d_min.
  double bridge_radius_m = 0.0;
  // Static pieces of one link whose ends face each other across a gap no longer than this, each
  // continuing the other's direction (within 45 degrees), are one pack that a link, clamp or other
  // harness hid in between (the paper's occlusions, Sec. 1); 0: 3 * d_max.
  double static_gap_max_m = 0.0;
  // Components with fewer points are noise; 0: a quarter of the points a harness piece as long
  // as it is thick shows, (d_min / spacing)^2 / 4, at least 10.
  std::int64_t noise_min_points = 0;
  // A component touches a link when one of its points is this close to the link surface; 0: the
  // largest link point distance plus d_min / 3.
  double touch_distance_m = 0.0;

  // Sec. 4.3: a segment whose deflection (this quantile of its points' distances from the
  // nearest link) exceeds the threshold hangs free: dynamic. A harness lying on its link reaches
  // its own diameter from it; 0: 1.5 * d_max.
  double deflection_threshold_m = 0.0;
  double deflection_quantile = 0.95;

  // Clamps: points within clamp_tolerance_m of a clamp body's surface are clamp points (0: 3 sigma
  // + 1 mm; a clamp without a mesh, a URDF clamp link, is its box); a dynamic segment is bounded by
  // a clamp when at least clamp_min_points of its points lie within clamp_reach_m beyond one of the
  // clamp's mounting surfaces (0: d_max / 2) - or when it is tracked into the clamp
  // (clamp_rope_tracking.h).
  double clamp_tolerance_m = 0.0;
  double clamp_reach_m = 0.0;
  std::int64_t clamp_min_points = 3;
  // A dynamic segment seen out of one clamp only, its other end hidden (behind the robot or
  // another harness), is taken to run to a clamp that holds no segment, when its open end lies
  // nearer that clamp than its own clamp does: dress packs run from clamp to clamp. The twin marks
  // that clamp as inferred (HarnessSegment::inferred_clamps) and the rope can then be simulated.
  bool infer_hidden_ends = true;

  // Sec. 4.2: a joint's cutting plane slices the static harness points within this distance of
  // where the joint axis meets the harness (the cross-section of a large arm plus a harness).
  double joint_plane_radius_m = 0.4;
};

// The stage's parameters from `stages: segmentation:` (absent keys keep the defaults). Throws
// InputError at the key's line for an unknown key, a value that is not a number, or one out of
// range (negative, a quantile outside (0, 1], d_min > d_max, ...).
SegmentationParams segmentationParamsFrom(const StageParams& stage);

}  // namespace twin
