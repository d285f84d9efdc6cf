# The command line: one file per command on a small command table (tools/cli/).
add_executable(vgrasp cli/main.cc cli/options.cc cli/experiment.cc cli/render.cc cli/perceive.cc
               cli/training_data.cc cli/calibrate.cc)
target_link_libraries(vgrasp PRIVATE vgrasp_sim vgrasp_core_pcl vgrasp_calibration spdlog::spdlog mujoco::mujoco)
if(VGRASP_HAVE_ROS)
  target_link_libraries(vgrasp PRIVATE vgrasp_hardware)
  target_compile_definitions(vgrasp PRIVATE VGRASP_HAVE_ROS=1)
endif()
target_compile_definitions(vgrasp PRIVATE VGRASP_SOURCE_DIR="${VGRASP_SOURCE_DIR}")

# Benchmarks: programs that print medians, never timed tests.
add_executable(vgrasp_bench_sim bench_sim.cc)
target_link_libraries(vgrasp_bench_sim PRIVATE vgrasp_sim)
target_compile_definitions(vgrasp_bench_sim PRIVATE VGRASP_SOURCE_DIR="${VGRASP_SOURCE_DIR}")
add_executable(vgrasp_bench_perception bench_perception.cc)
target_link_libraries(vgrasp_bench_perception PRIVATE vgrasp_sim)
target_compile_definitions(vgrasp_bench_perception PRIVATE VGRASP_SOURCE_DIR="${VGRASP_SOURCE_DIR}")
add_executable(vgrasp_bench_classifier bench_classifier.cc)
target_link_libraries(vgrasp_bench_classifier PRIVATE vgrasp_sim)
target_compile_definitions(vgrasp_bench_classifier PRIVATE VGRASP_SOURCE_DIR="${VGRASP_SOURCE_DIR}")
add_executable(vgrasp_bench_detection bench_detection.cc)
target_link_libraries(vgrasp_bench_detection PRIVATE vgrasp_sim)
target_compile_definitions(vgrasp_bench_detection PRIVATE VGRASP_SOURCE_DIR="${VGRASP_SOURCE_DIR}")
# Offline analysis of a trial log: grasps that had the background between the fingers.
add_executable(vgrasp_analyse_failures analyse_failures.cc)
target_link_libraries(vgrasp_analyse_failures PRIVATE vgrasp_sim mujoco::mujoco nlohmann_json::nlohmann_json)
target_compile_definitions(vgrasp_analyse_failures PRIVATE VGRASP_SOURCE_DIR="${VGRASP_SOURCE_DIR}")
