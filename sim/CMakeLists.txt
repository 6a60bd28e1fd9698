find_package(embree 3 REQUIRED)

# Bullet in double precision (DESIGN.md, LIBRARY_NOTES): find_package(Bullet) gives the float
# libraries, so the *-float64 ones are found by name, and every file that includes Bullet headers
# gets BT_USE_DOUBLE_PRECISION (only the .cpp files of this module do: Bullet stays out of headers).
find_path(BULLET_FLOAT64_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
set(_twin_bullet_libs)
foreach(_lib BulletSoftBody BulletDynamics BulletCollision LinearMath)
  find_library(BULLET_${_lib}_FLOAT64 NAMES ${_lib}-float64 REQUIRED)
  list(APPEND _twin_bullet_libs ${BULLET_${_lib}_FLOAT64})
endforeach()

twin_module(twin_sim)
target_include_directories(twin_sim SYSTEM PRIVATE ${BULLET_FLOAT64_INCLUDE_DIR})
target_compile_definitions(twin_sim PRIVATE BT_USE_DOUBLE_PRECISION)
target_link_libraries(twin_sim PUBLIC twin_core PRIVATE embree TBB::tbb ${_twin_bullet_libs})
add_library(twin::sim ALIAS twin_sim)
