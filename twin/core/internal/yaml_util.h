// yaml-cpp -> ConfigNode (config_node.h). Kept behind this header so that no public header names
// yaml-cpp types; code that needs a YAML tree uses twin::parseYamlText / twin::loadYamlFile.
#pragma once

#include <string>

#include "twin/core/config_node.h"

namespace twin::internal {

// yaml-cpp 0.7 keeps duplicate map keys (Node lookup returns the first, iteration shows both), so
// the conversion walks every map and refuses a key seen before, naming both lines. Marks are
// 0-based in yaml-cpp; ConfigNode lines are 1-based.
ConfigNode parseYamlToConfigNode(const std::string& text, const std::string& name_for_errors);

}  // namespace twin::internal
