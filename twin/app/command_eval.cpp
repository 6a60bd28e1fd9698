// `twin eval OUT --truth DIR/truth [--json FILE]`: the accuracy of a pipeline run against the virtual
// scanner's truth, as one JSON document on stdout (eval_report.h lists the sections).
#include <cstdio>
#include <memory>

#include "twin/app/eval_report.h"
#include "twin/app/internal/command.h"
#include "twin/core/atomic_file.h"
#include "twin/core/error.h"

namespace twin::app {
namespace {

struct EvalOptions {
  std::string out_dir;
  std::string truth_dir;
  std::string json_file;
  bool json_only = false;  // the report in the --json file only, nothing on stdout
  EvalParams params;
};

int runEval(const EvalOptions& o) {
  if (!(o.params.harness_match_max_distance_m > 0.0)) {
    throw InputError("command line", "--harness-match-distance", "distance", "> 0 m",
                     std::to_string(o.params.harness_match_max_distance_m));
  }
  if (o.json_only && o.json_file.empty()) {
    throw InputError("command line", "--json-only", "--json", "a --json FILE to write the report to", "none");
  }
  const std::string text = evaluateOutputs(o.out_dir, o.truth_dir, o.params);
  if (!o.json_file.empty()) {
    const std::filesystem::path out = o.out_dir, truth = o.truth_dir;
    checkOutputIsNotInput(o.json_file, {out / "fit.json", out / "segmentation.ply", out / "twin.json", out / "cables.json",
                                        truth / "state.json", truth / "labels.ply", truth / "harness.json",
                                        truth / "cables.json"});
    writeFileAtomically(o.json_file, text);
  }
  if (!o.json_only) std::fwrite(text.data(), 1, text.size(), stdout);
  return 0;
}

}  // namespace

CommandSpec evalCommand() {
  return {"eval", "Score a pipeline run against the virtual scanner's truth",
          [](CLI::App& sub, const GlobalOptions&) -> CommandRunner {
            auto o = std::make_shared<EvalOptions>();
            sub.add_option("out", o->out_dir, "Folder of the run (fit.json, segmentation.ply, twin.json, cables.json)")
                ->required();
            sub.add_option("--truth", o->truth_dir, "truth/ folder written by twin synth")->required();
            sub.add_option("--json", o->json_file, "Also write the report to this file (atomically)");
            sub.add_flag("--json-only", o->json_only, "Write the report to the --json file only, not to stdout");
            sub.add_option("--harness-match-distance", o->params.harness_match_max_distance_m,
                           "Largest mean centerline distance (m) at which a found harness is matched to a truth one");
            return [o] { return runEval(*o); };
          }};
}

}  // namespace twin::app
