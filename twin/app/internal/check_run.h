// `twin check` without the command line: load the twin, build the collision scene, sample the
// clearances along the program, find the events (collision/). check_report.h writes the files.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "collision/clearance_sampling.h"
#include "collision/collision_scene.h"
#include "collision/environment_distance_field.h"
#include "collision/interference_events.h"
#include "twin/app/internal/check_inputs.h"

namespace twin::app {

struct CheckOptions {
  std::string twin_dir;
  std::string program;
  std::string out_dir;
  std::string ropes_file;
  bool exhaustive = false;
  bool fail_on_interference = false;
  bool simulate_ropes = true;
  double tolerance_m = 0.005;
  double voxel_m = 0.015;
  double exact_band_m = 0.02;
  // Two links of one robot pass within centimetres of each other by design (the wrist): they are
  // held to this margin, not the safety margin; 0 reports them only on contact.
  double self_margin_m = 0.0;
  bool quiet = false;
};

struct CheckRun {
  CheckOptions options;
  CheckInputs inputs;
  std::unique_ptr<EnvironmentDistanceField> field;
  std::unique_ptr<CollisionScene> scene;
  ClearanceTimeline timeline;
  std::vector<InterferenceEvent> events;
  double safety_margin_m = 0.05;
  double self_margin_m = 0.0;  // the margin between two links of one robot (at most the safety margin)
  double min_clearance_m = 0.0;  // infinity when nothing is checked
  double time_of_min_s = 0.0;
  int pair_of_min = -1;
  PairClearance at_min;
  bool pass = true;
  // Wall times, diagnostic: loading the inputs (with the rope simulation), the distance field,
  // sampling and events, everything.
  double inputs_seconds = 0.0, field_seconds = 0.0, sampling_seconds = 0.0, total_seconds = 0.0;

  SceneState stateAt(double t) const;
};

// Throws InputError for bad input (naming file and place).
CheckRun runCheck(const CheckOptions& options);

}  // namespace twin::app
