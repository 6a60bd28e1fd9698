#include "twin/app/internal/cell_inputs.h"

#include <cstdio>

#include "twin/core/error.h"
#include "twin/core/point_io.h"
#include "twin/core/robot_loader.h"

namespace twin::app {

std::vector<RobotModel> loadCellRobots(const CellConfig& cell, const std::vector<std::string>& package_path) {
  RobotLoadOptions load;
  for (const auto& p : package_path) load.search_roots.emplace_back(p);
  std::vector<RobotModel> robots;
  for (const RobotConfig& r : cell.robots) {
    try {
      robots.push_back(loadRobotModel(r.urdf, load));
    } catch (const InputError& e) {
      throw InputError(cell.file.string(), lineRef(r.urdf_line), "robots." + r.name + ".urdf", "a loadable URDF",
                       e.what());
    }
  }
  validateCellAgainstRobots(cell, robots);
  return robots;
}

PointCloud loadCellScans(const CellConfig& cell, bool quiet) {
  if (cell.scans.empty())
    throw InputError(cell.file.string(), "", "scans", "at least one scan file", "no `scans:` entry");
  PointReadOptions options;
  if (cell.crop) options.crop = CropRegion::makeBox(cell.crop->min, cell.crop->max);
  PointCloud all;
  for (const ScanInput& s : cell.scans) {
    PointReadStats stats;
    PointCloud c = readPointCloud(s.file, options, &stats);
    if (!quiet)
      std::fprintf(stderr, "twin: read %s: %zu points\n", s.file.string().c_str(), c.size());
    // Clouds with and without grid indices cannot be merged attribute by attribute; keep what
    // both have.
    if (!all.empty() && all.attributes() != c.attributes()) {
      const PointAttributes a = all.attributes(), b = c.attributes();
      PointAttributes common{a.colors && b.colors, a.intensity && b.intensity, a.grid_index && b.grid_index,
                             a.labels && b.labels, a.instances && b.instances};
      const auto strip = [&](PointCloud& p) {
        if (!common.colors) p.colors.clear();
        if (!common.intensity) p.intensity.clear();
        if (!common.grid_index) {
          p.scan_index.clear();
          p.row.clear();
          p.col.clear();
          p.scans.clear();
        }
        if (!common.labels) p.label.clear();
        if (!common.instances) p.instance.clear();
      };
      strip(all);
      strip(c);
    }
    all.append(c);
  }
  if (all.empty())
    throw InputError(cell.file.string(), lineRef(cell.scans.front().line), "scans",
                     "scans with points (inside the crop box)", "no point at all");
  return all;
}

}  // namespace twin::app
