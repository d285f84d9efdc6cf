# bench: the Backend interface, the experiment protocol, metrics and reports. Depends on core only.
add_library(vgrasp_bench INTERFACE)
target_include_directories(vgrasp_bench INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vgrasp_bench INTERFACE vgrasp_core)
