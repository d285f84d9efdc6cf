# bench: the Backend interface, the experiment (protocol, trial log, runner, reports). Depends on
# core only.
add_library(vgrasp_bench src/protocol.cc src/trial_log.cc src/runner.cc src/reports.cc
                         src/external_detector.cc)
target_include_directories(vgrasp_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vgrasp_bench PUBLIC vgrasp_core PRIVATE nlohmann_json::nlohmann_json)
