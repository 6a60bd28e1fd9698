// Scanner poses as the files give them: a PTX registration matrix turned into T_world_scanner (and
// the full affine map when it is not rigid), and the "twin_scan" header comments with which our
// PLY and PCD files carry the grids of their scans:
//
//   twin_scan <index> <rows> <cols> <r00 r01 r02 tx r10 r11 r12 ty r20 r21 r22 tz>
//             [affine <a00 a01 a02 a03 a10 ... a23>]
//
// (one line; T_world_scanner as the top 3x4 of its matrix, row-major, shortest round-trip decimal
// text; `affine` only for non-rigid registrations). Scans are listed in index order from 0.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "twin/core/point_cloud.h"

namespace twin::pointio {

// Sets grid.T_world_scanner (and grid.registration when `world_from_scanner` scales or shears) from
// a column-vector 4x4. Returns why it cannot, or nullopt: non-finite entries, a bottom row other
// than 0 0 0 1, a singular or mirroring 3x3 part.
std::optional<std::string> setScanPose(const Eigen::Matrix4d& world_from_scanner, ScanGrid& grid);

std::string formatScanComment(std::size_t index, const ScanGrid& grid);

// `text` is the comment's text ("twin_scan ..."). Returns false if it is another comment; appends
// the scan if it is ours; throws InputError naming `file` and `where` if it is ours but malformed
// (wrong count, bad number, index out of order, invalid pose, absurd grid size).
bool parseScanComment(std::string_view text, std::vector<ScanGrid>& scans,
                      const std::string& file, const std::string& where);

}  // namespace twin::pointio
