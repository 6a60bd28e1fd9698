// The "cables" section of `twin eval` (eval_report.h): OUT/cables.json of `twin cables` against
// truth/cables.json of `twin synth` for a before/after cell. Internal to twin/app.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

namespace twin::app {

struct CableSection {
  nlohmann::ordered_json cables = nlohmann::ordered_json::array();
  nlohmann::ordered_json not_found = nlohmann::ordered_json::array();  // truth cables without a curve
  nlohmann::ordered_json registration;  // null unless both files carry T_before_after
};

// Cables are matched by name; a described cable the truth lacks is an error naming its place.
CableSection evalCableSection(const std::filesystem::path& cables_file, const std::filesystem::path& truth_file);

}  // namespace twin::app
