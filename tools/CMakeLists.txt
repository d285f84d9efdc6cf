add_executable(vgrasp vgrasp_main.cc)
target_link_libraries(vgrasp PRIVATE vgrasp_sim vgrasp_core_pcl spdlog::spdlog mujoco::mujoco)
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
