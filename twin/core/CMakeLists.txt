twin_module(twin_core)
target_compile_definitions(twin_core PRIVATE TWIN_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(twin_core PUBLIC Eigen3::Eigen
  PRIVATE TBB::tbb yaml-cpp nlohmann_json::nlohmann_json urdfdom::urdfdom_model assimp::assimp Threads::Threads)
add_library(twin::core ALIAS twin_core)
