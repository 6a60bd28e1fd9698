twin_module(twin_collision)
target_link_libraries(twin_collision INTERFACE twin_core)
add_library(twin::collision ALIAS twin_collision)
