// `twin check TWIN_DIR --program NAME|FILE --out DIR [--exhaustive] [--fail-on-interference]
// [--ropes ropes.json]`: interference of the robot, its harnesses and ropes with themselves, other
// robots and the scanned environment along a program (collision/); writes DIR/report.json,
// DIR/clearance.csv and DIR/report.html (check_files.md). Exit 1 with --fail-on-interference when
// the verdict is fail, 2 for bad input.
#include <cstdio>
#include <memory>

#include "twin/app/internal/check_report.h"
#include "twin/app/internal/check_run.h"
#include "twin/app/internal/command.h"
#include "twin/app/output_folder.h"
#include "twin/core/atomic_file.h"
#include "twin/core/error.h"

namespace twin::app {
namespace {

int runCheckCommand(const CheckOptions& o) {
  CheckRun run = runCheck(o);
  namespace fs = std::filesystem;
  const fs::path out = o.out_dir;
  checkOutputIsNotInput(out / "report.json", {fs::path(o.twin_dir) / "twin.json"});
  OutputFolder folder(out);
  writeFileAtomically(folder.staging() / "report.json", checkReportJson(run));
  writeFileAtomically(folder.staging() / "clearance.csv", checkClearanceCsv(run));
  writeFileAtomically(folder.staging() / "report.html", checkReportHtml(run));
  folder.commit();
  if (!o.quiet) {
    std::printf("%s: %s, %zu events, min clearance %.1f mm at %.3f s (margin %.1f mm)\n%s\n",
                run.inputs.motion.program.c_str(), run.pass ? "pass" : "fail", run.events.size(),
                run.min_clearance_m * 1000.0, run.time_of_min_s, run.safety_margin_m * 1000.0,
                (out / "report.html").string().c_str());
  }
  return o.fail_on_interference && !run.pass ? 1 : 0;
}

}  // namespace

CommandSpec checkCommand() {
  return {"check", "Interference check of a program against the twin (report.json, clearance.csv, report.html)",
          [](CLI::App& sub, const GlobalOptions& global) -> CommandRunner {
            auto o = std::make_shared<CheckOptions>();
            sub.add_option("twin", o->twin_dir, "Twin folder (twin build --out)")->required();
            sub.add_option("--program", o->program, "A program name of twin.json, or a program .yaml / trajectory .csv")
                ->required();
            sub.add_option("--out", o->out_dir, "Output folder")->required();
            sub.add_flag("--exhaustive", o->exhaustive,
                         "Slow reference: dense sampling, exact distances, no distance field");
            sub.add_flag("--fail-on-interference", o->fail_on_interference, "Exit 1 when the verdict is fail");
            sub.add_option("--ropes", o->ropes_file, "Rope states (ropes.json of twin simulate) instead of simulating");
            auto no_ropes = std::make_shared<bool>(false);
            sub.add_flag("--no-ropes", *no_ropes, "Do not simulate the dynamic harnesses");
            sub.add_option("--tolerance", o->tolerance_m, "Sampling tolerance (m): the most any pair closes between samples");
            sub.add_option("--voxel", o->voxel_m, "Distance-field voxel (m)");
            sub.add_option("--self-margin", o->self_margin_m,
                           "Margin (m) between two links of one robot (default 0: only contact is an event)");
            return [o, no_ropes, &global] {
              o->quiet = global.quiet;
              o->simulate_ropes = !*no_ropes;
              return runCheckCommand(*o);
            };
          }};
}

}  // namespace twin::app
