# bench: the Backend interface, the experiment protocol, metrics and reports. Depends on core only.
add_library(vgrasp_bench src/experiment.cc)
target_include_directories(vgrasp_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vgrasp_bench PUBLIC vgrasp_core PRIVATE nlohmann_json::nlohmann_json)
