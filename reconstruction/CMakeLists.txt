twin_module(twin_reconstruction DEPS twin_core)
add_library(twin::reconstruction ALIAS twin_reconstruction)
# Link-point removal runs its per-point distance queries in parallel (TBB).
target_link_libraries(twin_reconstruction PRIVATE TBB::tbb)
# CGAL's exact predicates and constructions (convex hulls, corefinement) use GMP and MPFR.
target_link_libraries(twin_reconstruction PRIVATE gmp mpfr)
