#include "twin/core/clamp_model.h"

#include <cstdlib>

#include "twin/core/config_node.h"
#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"
#include "twin/core/internal/yaml_util.h"
#include "twin/core/mesh_io.h"

#ifndef TWIN_ASSETS_DIR
#define TWIN_ASSETS_DIR ""
#endif

namespace twin {

std::vector<std::filesystem::path> defaultClampRoots() {
  std::vector<std::filesystem::path> roots;
  if (const char* env = std::getenv("TWIN_ASSETS_DIR"); env && *env) roots.emplace_back(std::filesystem::path(env) / "clamps");
  if (*TWIN_ASSETS_DIR) roots.emplace_back(std::filesystem::path(TWIN_ASSETS_DIR) / "clamps");
  return roots;
}

ClampModel loadClampModel(const std::string& model, const std::vector<std::filesystem::path>& roots) {
  std::filesystem::path file;
  const std::filesystem::path as_path(model);
  if (as_path.has_parent_path() || as_path.extension() == ".yaml") {
    file = as_path;
  } else {
    std::string searched;
    for (const auto& r : roots) {
      const auto candidate = r / (model + ".yaml");
      if (std::filesystem::is_regular_file(candidate)) {
        file = candidate;
        break;
      }
      searched += (searched.empty() ? "" : ", ") + r.string();
    }
    if (file.empty()) {
      throw InputError(model, "", "clamp model", "a model <name>.yaml in the clamp folders",
                       "none in " + (searched.empty() ? std::string("(no folders)") : searched));
    }
  }
  const ConfigNode root = internal::parseYamlToConfigNode(internal::readTextFile(file), file.string());
  root.requireMap();
  ClampModel out;
  out.file = file;
  out.name = root.getString("name", file.stem().string());
  const ConfigNode& mesh = root.at("mesh");
  out.bore_radius_m = root.at("bore_radius").asDouble();
  if (!(out.bore_radius_m > 0 && out.bore_radius_m < 0.5)) {
    throw root.at("bore_radius").error("a bore radius in (0, 0.5) m", std::to_string(out.bore_radius_m));
  }
  std::filesystem::path mesh_file = mesh.asString();
  if (mesh_file.is_relative()) mesh_file = file.parent_path() / mesh_file;
  try {
    out.mesh = importMesh(mesh_file).mesh;
  } catch (const InputError& e) {
    throw mesh.error("a readable clamp mesh", e.what());
  }
  return out;
}

}  // namespace twin
