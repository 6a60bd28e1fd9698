// `twin info FILE`: what a scan, URDF, program or cell holds.
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "twin/app/internal/command.h"
#include "twin/app/internal/describe.h"
#include "twin/core/error.h"
#include "twin/core/robot_loader.h"

namespace twin::app {
namespace {

struct InfoOptions {
  std::string file;
  std::string robot;  // URDF for programs
  std::vector<std::string> package_path;
  double dt = 0.01;
  bool json = false;
};

std::string lowerExtension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// A YAML program has top-level `steps:`; a cell has `robots:` or `scans:`.
bool yamlIsProgram(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "file", "a readable file", "cannot open it");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("steps:", 0) == 0 || line.rfind("program:", 0) == 0) return true;
    if (line.rfind("robots:", 0) == 0 || line.rfind("scans:", 0) == 0 || line.rfind("cell:", 0) == 0) return false;
  }
  return false;
}

int runInfo(const InfoOptions& o, const GlobalOptions& global) {
  if (!std::filesystem::exists(o.file)) {
    throw InputError(o.file, "", "file", "an existing file", "no such file");
  }
  if (!(o.dt > 0 && o.dt <= 10)) {
    throw InputError("command line", "--dt", "sample step", "0 < dt <= 10 s", std::to_string(o.dt));
  }
  DescribeOptions options;
  options.quiet = global.quiet;
  for (const auto& p : o.package_path) options.package_roots.emplace_back(p);
  RobotLoadOptions load;
  load.search_roots = options.package_roots;

  const std::string ext = lowerExtension(o.file);
  nlohmann::ordered_json doc;
  if (ext == ".urdf") {
    doc = describeRobot(loadRobotModel(o.file, load));
  } else if (ext == ".csv" || ((ext == ".yaml" || ext == ".yml") && yamlIsProgram(o.file))) {
    if (o.robot.empty()) {
      throw InputError(o.file, "", "--robot", "the URDF of the robot the program drives",
                       "no --robot given");
    }
    doc = describeProgram(o.file, loadRobotModel(o.robot, load), o.dt);
  } else if (ext == ".yaml" || ext == ".yml") {
    doc = describeCell(o.file, options, o.dt);
  } else {
    doc = describeScan(o.file, options);  // unknown extensions are refused by the point reader
  }
  const std::string text = o.json ? doc.dump(2) + "\n" : renderText(doc);
  std::fwrite(text.data(), 1, text.size(), stdout);
  return 0;
}

}  // namespace

CommandSpec infoCommand() {
  return {"info", "Describe a scan, URDF, program or cell",
          [](CLI::App& sub, const GlobalOptions& global) -> CommandRunner {
            auto o = std::make_shared<InfoOptions>();
            sub.add_option("file", o->file, "Scan (.ptx .ply .pcd .xyz .txt), robot (.urdf), program (.yaml .csv) or cell (.yaml)")
                ->required();
            sub.add_option("--robot", o->robot, "URDF of the robot a program drives");
            sub.add_option("--package-path", o->package_path, "Roots for package:// mesh paths");
            sub.add_option("--dt", o->dt, "Sample step for programs (s)");
            sub.add_flag("--json", o->json, "JSON instead of text");
            return [o, &global] { return runInfo(*o, global); };
          }};
}

}  // namespace twin::app
