find_package(GTest REQUIRED)
include(GoogleTest)

# Paths the tests read: the repository (assets, scenarios, bad-input corpus) and ../shared (real
# robot models and scan samples, never copied into the repository).
set(TWIN_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder beside the checkout")
add_library(twin_test_support INTERFACE)
target_include_directories(twin_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(twin_test_support INTERFACE
  TWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TWIN_SHARED_DIR="${TWIN_SHARED_DIR}"
  TWIN_BINARY="$<TARGET_FILE:twin>")
# TBB: tests that run a stage with one thread and with two (tbb::global_control).
target_link_libraries(twin_test_support INTERFACE GTest::gtest GTest::gtest_main GTest::gmock TBB::tbb)

# One executable per test file, so a module's tests build and fail on their own.
function(twin_add_tests folder lib)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  foreach(_t ${_tests})
    get_filename_component(_name ${_t} NAME_WE)
    add_executable(${_name} ${_t})
    target_link_libraries(${_name} PRIVATE ${lib} twin_test_support)
    add_dependencies(${_name} twin)  # end-to-end tests (and those that synthesize cells) run it
    gtest_discover_tests(${_name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS ${folder})
  endforeach()
endfunction()

twin_add_tests(core twin_core)
twin_add_tests(reconstruction twin_reconstruction)
twin_add_tests(sim twin_sim)
twin_add_tests(collision twin_collision)
twin_add_tests(app twin_app)
