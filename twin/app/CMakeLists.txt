file(GLOB _app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM _app_srcs ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(twin_app STATIC ${_app_srcs})
target_include_directories(twin_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twin_app PUBLIC twin_core twin_reconstruction twin_collision twin_sim
  PRIVATE spdlog::spdlog TBB::tbb urdfdom::urdfdom_model)  # twin_urdf.cpp re-reads the source URDF
target_link_libraries(twin_app PUBLIC CLI11::CLI11 nlohmann_json::nlohmann_json)
# `twin demo` finds scenarios/demo in the working folder or, failing that, in the source tree.
target_compile_definitions(twin_app PRIVATE TWIN_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_executable(twin main.cpp)
target_link_libraries(twin PRIVATE twin_app)
set_target_properties(twin PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
