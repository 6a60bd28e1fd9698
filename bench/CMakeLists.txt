# Benchmarks compare each hot stage with a peer side by side in one run; they are not tests.
# Only benchmarks link PCL. Debian's VTK config (pulled in by PCL) needs MPI::MPI_C, so MPI's C
# component is looked up first (LIBRARY_NOTES, "Packages and CMake").
find_package(MPI COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)

# twin_add_bench(<name> <source>... [LIBS <targets>...]): one executable per benchmark, in bin/,
# including from the repository root ("bench/...", "twin/core/...") and knowing TWIN_SOURCE_DIR
# (for scenarios and assets).
function(twin_add_bench name)
  cmake_parse_arguments(B "" "" "LIBS" ${ARGN})
  add_executable(${name} ${B_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${B_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE TWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

# Our streaming PLY reader against pcl::io::loadPLYFile on a 10M-point binary PLY.
twin_add_bench(ply_read_bench ply_read_bench.cpp LIBS twin_core ${PCL_LIBRARIES})
target_include_directories(ply_read_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(ply_read_bench PRIVATE ${PCL_DEFINITIONS})

# The virtual scanner's Embree ray caster against a CGAL AABB-tree ray caster on the demo cell.
find_package(CGAL REQUIRED)
twin_add_bench(ray_cast_bench ray_cast_bench.cpp LIBS twin_sim twin_core CGAL::CGAL TBB::tbb)
target_include_directories(ray_cast_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(ray_cast_bench PRIVATE TWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The articulated fit against PCL GICP run link by link (Kawasaki's order) on synthesized cells.
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search registration)
twin_add_bench(articulated_fit_bench articulated_fit_bench.cpp LIBS twin_reconstruction twin_core ${PCL_LIBRARIES}
  nlohmann_json::nlohmann_json)
target_include_directories(articulated_fit_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(articulated_fit_bench PRIVATE ${PCL_DEFINITIONS})

# Harness segmentation: time of each step and candidate points per second on synthesized cells.
twin_add_bench(harness_segmentation_bench harness_segmentation_bench.cpp LIBS twin_reconstruction twin_core)

# Colored ICP against plain point-to-plane ICP: time and pose error side by side (flat board; optional board scene).
twin_add_bench(colored_icp_bench colored_icp_bench.cpp LIBS twin_reconstruction twin_core nlohmann_json::nlohmann_json)

# Dynamic harness reconstruction on synthesized cells: stage times and accuracy, against CGAL's mean curvature skeleton.
twin_add_bench(harness_reconstruction_bench harness_reconstruction_bench.cpp LIBS twin_reconstruction twin_core CGAL::CGAL nlohmann_json::nlohmann_json)

# Ropes along a program: simulated seconds per wall second, two 100-node ropes on a six-axis robot.
twin_add_bench(rope_program_bench rope_program_bench.cpp LIBS twin_sim twin_core)

# Branched harness reconstruction (Reeb graph, SAT boxes, Dijkstra tree, union mesh) on a synthesized cell's branched harnesses.
twin_add_bench(branched_harness_bench branched_harness_bench.cpp LIBS twin_reconstruction twin_core nlohmann_json::nlohmann_json)

# Environment clearance: our distance field against FCL's octree distance, and the whole check in program seconds per wall second.
twin_add_bench(clearance_bench clearance_bench.cpp LIBS twin_collision twin_core fcl octomap)
