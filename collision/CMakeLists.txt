twin_module(twin_collision DEPS twin_core)
add_library(twin::collision ALIAS twin_collision)
