// `twin cables --before B --after A --cable NAME=R,G,B[:TOL] ... --out DIR`: the cables that were
// laid between two coloured scans (cable-description-before-after): colored ICP, the difference,
// colour classes, ordering, B-spline and Bezier curves with the paper's Table 1 figures.
#include <charconv>
#include <cstdio>
#include <memory>
#include <set>

#include "reconstruction/cable_description.h"
#include "twin/app/internal/cables_output.h"
#include "twin/app/internal/command.h"
#include "twin/app/output_folder.h"
#include "twin/core/error.h"
#include "twin/core/point_io.h"

namespace twin::app {
namespace {

struct CablesOptions {
  std::string before, after, out;
  std::vector<std::string> cables;
  double theta_mm = 0.0;  // 0: the default
  std::string registration = "colored";
  int sor_neighbours = 0;
  double sor_std_ratio = -1.0;
};

[[noreturn]] void badCable(const std::string& text, const std::string& found) {
  throw InputError("command line", "--cable " + text, "cable",
                   "NAME=R,G,B[:TOL][@RADIUS_MM] with R, G, B in 0..255, TOL > 0 (RGB distance), RADIUS_MM > 0",
                   found);
}

double parseNumber(const std::string& text, const std::string& whole) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != end) badCable(whole, "\"" + text + "\" is not a number");
  return v;
}

CableColorTarget parseCable(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) badCable(text, "no NAME= before the colour");
  CableColorTarget t;
  t.name = text.substr(0, eq);
  std::string rest = text.substr(eq + 1);
  const auto at = rest.find('@');
  if (at != std::string::npos) {
    const double r = parseNumber(rest.substr(at + 1), text);
    if (!(r > 0.05 && r <= 100)) badCable(text, "radius " + rest.substr(at + 1) + " mm");
    t.radius_m = r * 1e-3;
    rest = rest.substr(0, at);
  }
  const auto colon = rest.find(':');
  if (colon != std::string::npos) {
    t.tolerance = parseNumber(rest.substr(colon + 1), text);
    if (!(t.tolerance > 0 && t.tolerance <= 442)) badCable(text, "tolerance " + rest.substr(colon + 1));
    rest = rest.substr(0, colon);
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= rest.size(); ++i) {
    if (i == rest.size() || rest[i] == ',') {
      parts.push_back(rest.substr(start, i - start));
      start = i + 1;
    }
  }
  if (parts.size() != 3) badCable(text, std::to_string(parts.size()) + " colour components");
  for (std::size_t c = 0; c < 3; ++c) {
    const double v = parseNumber(parts[c], text);
    if (!(v >= 0 && v <= 255 && v == std::floor(v))) badCable(text, "colour component " + parts[c]);
    t.color[c] = std::uint8_t(v);
  }
  return t;
}

PointCloud readColoredScan(const std::string& file) {
  PointCloud cloud = readPointCloud(file);
  if (cloud.empty()) throw InputError(file, "", "points", "a scan with points", "none");
  if (!cloud.hasColors()) throw InputError(file, "header", "red, green, blue", "a colour for every point", "no colours");
  return cloud;
}

// The output folder replaces whatever is at --out: it must not hold the inputs.
void checkOutFolder(const std::filesystem::path& out, const std::vector<std::string>& inputs) {
  const std::filesystem::path target = std::filesystem::absolute(out).lexically_normal();
  for (const std::string& in : inputs) {
    const std::filesystem::path p = std::filesystem::absolute(in).lexically_normal();
    const auto rel = p.lexically_relative(target);
    if (!rel.empty() && *rel.begin() != "..") {
      throw InputError("command line", "--out " + out.string(), "out",
                       "a folder that does not hold the input scans (it is replaced)", in);
    }
  }
}

int runCables(const CablesOptions& o, const GlobalOptions& global) {
  std::vector<CableColorTarget> targets;
  std::set<std::string> names, files;
  for (const std::string& c : o.cables) {
    targets.push_back(parseCable(c));
    if (!names.insert(targets.back().name).second || !files.insert(curveFileName(targets.back().name, "")).second) {
      badCable(c, "a second cable named " + targets.back().name);
    }
  }
  CablesInputs inputs;
  inputs.before = o.before;
  inputs.after = o.after;
  CableDescriptionParams& p = inputs.params;
  if (o.registration == "colored") {
    p.registration = CableRegistration::kColoredIcp;
  } else if (o.registration == "point-to-plane") {
    p.registration = CableRegistration::kPointToPlane;
  } else {
    p.registration = CableRegistration::kNone;
  }
  if (o.theta_mm != 0.0) {
    if (!(o.theta_mm > 0 && o.theta_mm < 1000)) {
      throw InputError("command line", "--theta-mm", "theta", "a distance in 0..1000 mm", std::to_string(o.theta_mm));
    }
    p.difference.theta_m = o.theta_mm * 1e-3;
  }
  if (o.sor_neighbours != 0) p.outliers.neighbours = std::size_t(o.sor_neighbours);
  if (o.sor_std_ratio >= 0) p.outliers.std_ratio = o.sor_std_ratio;
  checkOutFolder(o.out, {o.before, o.after});

  const PointCloud before = readColoredScan(o.before);
  const PointCloud after = readColoredScan(o.after);
  const CableDescriptionResult result = describeCables(before, after, targets, p);

  OutputFolder folder(o.out);
  writeCablesOutputs(folder.staging(), inputs, after, result);
  folder.commit();
  if (!global.quiet) {
    const RegistrationResult& r = result.registration;
    if (!r.scales.empty()) {
      const RegistrationScaleReport& last = r.scales.back();
      std::fprintf(stderr, "twin cables: %s: %d iterations over %zu scales, fitness %.3f, rmse %.3f mm, %.2f s\n",
                   toString(result.registration_method), r.iterations, r.scales.size(), last.fitness,
                   last.inlier_rmse_m * 1e3, r.seconds);
    }
    std::fprintf(stderr, "twin cables: difference above %.2f mm: %zu of %zu after points, %.2f s; total %.2f s\n",
                 result.difference.theta_m * 1e3, result.difference.candidates.size(), result.difference.after_points,
                 result.difference.seconds, result.seconds);
    std::fputs(cablesTable(result).c_str(), stdout);
    std::printf("twin cables: -> %s\n", folder.target().string().c_str());
  }
  return 0;
}

}  // namespace

CommandSpec cablesCommand() {
  return {"cables", "Find the cables laid between a before and an after coloured scan and describe them by curves",
          [](CLI::App& sub, const GlobalOptions& global) -> CommandRunner {
            auto o = std::make_shared<CablesOptions>();
            sub.add_option("--before", o->before, "Coloured scan before the cables were laid (PLY, PCD, PTX, XYZ)")
                ->required();
            sub.add_option("--after", o->after, "Coloured scan after")->required();
            sub.add_option("--cable", o->cables,
                           "NAME=R,G,B[:TOL][@RADIUS_MM]: a cable's colour (0..255), RGB tolerance (default 90) and "
                           "radius if known (default: estimated)")
                ->required();
            sub.add_option("--out", o->out, "Output folder (replaced when complete)")->required();
            sub.add_option("--theta-mm", o->theta_mm, "Difference threshold theta (mm; default 1.2)");
            sub.add_option("--registration", o->registration, "colored (default), point-to-plane or none")
                ->check(CLI::IsMember({"colored", "point-to-plane", "none"}));
            sub.add_option("--outlier-neighbours", o->sor_neighbours, "Statistical outlier removal: k (default 16)")
                ->check(CLI::Range(1, 1000));
            sub.add_option("--outlier-std", o->sor_std_ratio, "Statistical outlier removal: std ratio (default 3)")
                ->check(CLI::Range(0.0, 100.0));
            return [o, &global] { return runCables(*o, global); };
          }};
}

}  // namespace twin::app
