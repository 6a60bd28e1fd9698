twin_module(twin_reconstruction DEPS twin_core)
add_library(twin::reconstruction ALIAS twin_reconstruction)
