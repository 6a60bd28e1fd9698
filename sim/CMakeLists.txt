twin_module(twin_sim)
target_link_libraries(twin_sim INTERFACE twin_core)
add_library(twin::sim ALIAS twin_sim)
