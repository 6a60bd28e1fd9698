# FCL (built with octomap, LIBRARY_NOTES) for mesh and capsule distances; nanoflann (header-only)
# for the environment's k-d tree; TBB for the blocks of time sampled in parallel. GLOBAL so that the clearance benchmark can link FCL's octree too.
find_package(fcl REQUIRED GLOBAL)
find_package(octomap REQUIRED GLOBAL)
twin_module(twin_collision DEPS twin_core)
target_link_libraries(twin_collision PRIVATE fcl octomap TBB::tbb)
add_library(twin::collision ALIAS twin_collision)
