# Generators for the project's own assets (the demo robot, clamp models).
# make_demo_assets writes assets/robots/ht_r6 and assets/clamps (committed; rerun after changes).
add_executable(make_demo_assets
  make_demo_assets.cpp
  demo_assets/shapes.cpp
  demo_assets/ht_r6_links.cpp
  demo_assets/ht_r6_robot.cpp
  demo_assets/clamps.cpp)
target_include_directories(make_demo_assets PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(make_demo_assets PRIVATE TWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(make_demo_assets PRIVATE twin_core)
