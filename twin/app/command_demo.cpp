// `twin demo [--out DIR]`: the whole product on the embedded demo cell, end to end — the virtual
// laser scanner scans scenarios/demo (DIR/scan: scans, truth, cell.yaml), `twin build` makes the
// twin from those scans alone (DIR/twin), `twin check` runs the cell's taught program against it
// (DIR/check: report.json, clearance.csv, report.html) and `twin eval` scores the twin against the
// scanner's truth (DIR/eval.json). Prints the path of report.html and three lines: what the twin
// holds and how close it is to the truth, the program's verdict, and the time of each step.
//
// Each step is the same `twin` subcommand a user would run (runTwin with its arguments), so the
// demo exercises exactly the shipped path. A step that fails stops the demo with its exit status;
// a fit that did not converge (build exits 1) is reported and the demo goes on, since the twin is
// still written and says so.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "twin/app/cli.h"
#include "twin/app/internal/command.h"
#include "twin/app/internal/demo_summary.h"
#include "twin/core/error.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::json;

struct DemoOptions {
  std::string out = "out/demo";
  std::string cell;     // default: scenarios/demo/cell.yaml (working folder, then the source tree)
  std::string program;  // default: the twin's first program
};

fs::path defaultCell() {
  const fs::path here = fs::path("scenarios") / "demo" / "cell.yaml";
  if (fs::is_regular_file(here)) return here;
  return fs::path(TWIN_SCENARIOS_DIR) / "demo" / "cell.yaml";
}

// Runs one `twin` subcommand in this process; returns its exit status.
int runStep(const std::vector<std::string>& args) {
  std::vector<std::string> words = {"twin", "--quiet"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  return runTwin(int(words.size()), argv.data());
}

Json readJson(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InternalError("twin demo: " + file.string() + " was not written by the step before");
  std::ostringstream s;
  s << in.rdbuf();
  try {
    return Json::parse(s.str());
  } catch (const Json::exception& e) {
    throw InternalError("twin demo: " + file.string() + " is not JSON: " + e.what());
  }
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int runDemo(const DemoOptions& o, const GlobalOptions& global) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path out(o.out);
  const fs::path cell = o.cell.empty() ? defaultCell() : fs::path(o.cell);
  const fs::path scan = out / "scan", twin = out / "twin", check = out / "check";
  auto say = [&](const char* what) {
    if (!global.quiet) std::fprintf(stderr, "twin demo: %s\n", what);
  };

  say("scanning the demo cell with the virtual laser scanner");
  if (int s = runStep({"synth", cell.string(), "--out", scan.string()}); s != 0) return s;
  const double t_synth = seconds(t0);

  say("building the twin from the scans (fit, segmentation, reconstruction, export)");
  const int build_status = runStep({"build", (scan / "cell.yaml").string(), "--out", twin.string()});
  if (build_status != 0 && build_status != 1) return build_status;
  const double t_build = seconds(t0) - t_synth;

  const Json twin_json = readJson(twin / "twin.json");
  std::string program = o.program;
  if (program.empty()) {
    const Json programs = twin_json.value("programs", Json::array());
    if (programs.empty()) {
      throw InputError(cell.string(), "programs", "programs", "at least one taught program to check", "none");
    }
    program = programs[0].value("name", "");
  }
  say("checking the taught program against the twin (robot, harnesses, ropes, environment)");
  if (int s = runStep({"check", twin.string(), "--program", program, "--out", check.string()}); s != 0) return s;
  const double t_check = seconds(t0) - t_synth - t_build;

  say("scoring the twin against the scanner's truth");
  if (int s = runStep({"eval", twin.string(), "--truth", (scan / "truth").string(), "--json", (out / "eval.json").string(),
                       "--json-only"});
      s != 0) {
    return s;
  }
  const Json eval = readJson(out / "eval.json");
  const Json report = readJson(check / "report.json");

  std::printf("%s\n", (check / "report.html").string().c_str());
  std::printf("twin: %s%s\n", demoTwinLine(twin_json, eval).c_str(),
              build_status == 1 ? " (the fit did not converge: see twin/fit.json)" : "");
  std::printf("check: %s\n", demoCheckLine(report).c_str());
  std::printf("time: %.1f s (scan %.1f, build %.1f, check %.1f, eval %.1f)\n", seconds(t0), t_synth, t_build, t_check,
              seconds(t0) - t_synth - t_build - t_check);
  return build_status;
}

}  // namespace

CommandSpec demoCommand() {
  return {"demo", "Scan the demo cell, build its twin, check its program, print the report's path and a summary",
          [](CLI::App& sub, const GlobalOptions& global) -> CommandRunner {
            auto o = std::make_shared<DemoOptions>();
            sub.add_option("--out", o->out, "Folder for everything the demo writes (default out/demo)");
            sub.add_option("--cell", o->cell, "Another virtual cell instead of scenarios/demo/cell.yaml");
            sub.add_option("--program", o->program, "The program to check (default: the cell's first)");
            return [o, &global] { return runDemo(*o, global); };
          }};
}

}  // namespace twin::app
