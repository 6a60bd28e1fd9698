#include "sim/environment_boxes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <unordered_map>

#include "sim/internal/number_text.h"
#include "twin/core/error.h"
#include "twin/core/mesh_primitives.h"

namespace twin::sim {
namespace {

using Cell = std::array<std::int64_t, 3>;

// 21 bits per axis after offsetting: +-1e6 voxels covers +-40 km at 4 cm.
std::uint64_t packKey(const Cell& c) {
  constexpr std::int64_t kOff = 1 << 20;
  return (static_cast<std::uint64_t>(c[2] + kOff) << 42) | (static_cast<std::uint64_t>(c[1] + kOff) << 21) |
         static_cast<std::uint64_t>(c[0] + kOff);
}

}  // namespace

EnvironmentBoxesResult environmentBoxes(const std::vector<Eigen::Vector3f>& points,
                                        const std::vector<Eigen::AlignedBox3d>& regions,
                                        const EnvironmentBoxesParams& params) {
  if (!(params.voxel_m > 0.0) || !std::isfinite(params.voxel_m)) {
    throw InputError("", "environment boxes", "voxel_m", "a finite size > 0 m", internal::numberText(params.voxel_m));
  }
  if (params.min_points < 1) {
    throw InputError("", "environment boxes", "min_points", "at least 1", std::to_string(params.min_points));
  }
  EnvironmentBoxesResult out;
  const double v = params.voxel_m;
  constexpr std::int64_t kLimit = (1 << 20) - 1;
  std::unordered_map<std::uint64_t, std::pair<Cell, int>> counts;
  for (const Eigen::Vector3f& pf : points) {
    if (!pf.allFinite()) continue;
    const Eigen::Vector3d p = pf.cast<double>();
    if (!regions.empty() &&
        std::none_of(regions.begin(), regions.end(), [&](const Eigen::AlignedBox3d& r) { return r.contains(p); })) {
      continue;
    }
    Cell c;
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      const double q = std::floor(p[k] / v);
      ok = ok && std::abs(q) < static_cast<double>(kLimit);
      c[k] = ok ? static_cast<std::int64_t>(q) : 0;
    }
    if (!ok) continue;
    ++out.points_used;
    auto [it, fresh] = counts.try_emplace(packKey(c), c, 0);
    ++it->second.second;
  }
  // Occupied voxels in (z, y, x) order.
  std::vector<Cell> cells;
  for (const auto& [key, value] : counts) {
    if (value.second >= params.min_points) cells.push_back(value.first);
    else ++out.noise_voxels;
  }
  std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) {
    return std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]);
  });
  out.voxels = cells.size();
  // 1. Runs along x within each (y, z) row: (z, y, x0) -> x1 (exclusive).
  struct Run { std::int64_t x0, x1; };
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<Run>> rows;  // (z, y) -> runs
  for (std::size_t i = 0; i < cells.size();) {
    std::size_t j = i + 1;
    while (j < cells.size() && cells[j][2] == cells[i][2] && cells[j][1] == cells[i][1] &&
           cells[j][0] == cells[j - 1][0] + 1) {
      ++j;
    }
    rows[{cells[i][2], cells[i][1]}].push_back({cells[i][0], cells[j - 1][0] + 1});
    i = j;
  }
  // 2. Equal runs of consecutive y rows in one layer: rectangles (x0, x1, y0, y1) per z.
  struct Rect { std::int64_t x0, x1, y0, y1; };
  std::map<std::int64_t, std::vector<Rect>> layers;
  for (auto& [zy, runs] : rows) {
    std::vector<Rect>& layer = layers[zy.first];
    for (const Run& run : runs) {
      // Extend a rectangle that ends at the previous row with the same x span.
      bool merged = false;
      for (Rect& r : layer) {
        if (r.y1 == zy.second && r.x0 == run.x0 && r.x1 == run.x1) {
          r.y1 = zy.second + 1;
          merged = true;
          break;
        }
      }
      if (!merged) layer.push_back({run.x0, run.x1, zy.second, zy.second + 1});
    }
  }
  // 3. Equal rectangles of consecutive layers: boxes.
  struct Block { std::int64_t x0, x1, y0, y1, z0, z1; };
  std::vector<Block> blocks, open;
  for (auto& [layer_z, rects] : layers) {
    const std::int64_t z = layer_z;  // a plain variable: clang 14 cannot capture structured bindings
    std::vector<Block> next;
    for (const Rect& r : rects) {
      auto it = std::find_if(open.begin(), open.end(), [&](const Block& b) {
        return b.z1 == z && b.x0 == r.x0 && b.x1 == r.x1 && b.y0 == r.y0 && b.y1 == r.y1;
      });
      if (it != open.end()) {
        Block b = *it;
        b.z1 = z + 1;
        open.erase(it);
        next.push_back(b);
      } else {
        next.push_back({r.x0, r.x1, r.y0, r.y1, z, z + 1});
      }
    }
    for (const Block& b : open) blocks.push_back(b);  // not continued in this layer
    open = std::move(next);
  }
  for (const Block& b : open) blocks.push_back(b);
  std::sort(blocks.begin(), blocks.end(), [](const Block& a, const Block& b) {
    return std::tie(a.z0, a.y0, a.x0) < std::tie(b.z0, b.y0, b.x0);
  });
  if (blocks.size() > params.max_boxes) {
    throw InputError("", "environment boxes", "max_boxes",
                     "at most " + std::to_string(params.max_boxes) + " boxes (raise voxel_m)",
                     std::to_string(blocks.size()) + " boxes");
  }
  for (const Block& b : blocks) {
    EnvironmentBox box;
    const Eigen::Vector3d lo(b.x0 * v, b.y0 * v, b.z0 * v), hi(b.x1 * v, b.y1 * v, b.z1 * v);
    box.centre = 0.5 * (lo + hi);
    box.size = hi - lo;
    out.boxes.push_back(box);
  }
  return out;
}

Mesh environmentBoxMesh(const EnvironmentBox& box) {
  return makeBox(box.size).transformed(Eigen::Isometry3d(Eigen::Translation3d(box.centre)));
}

}  // namespace twin::sim
