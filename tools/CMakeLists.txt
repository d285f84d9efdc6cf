add_executable(vgrasp vgrasp_main.cc)
target_link_libraries(vgrasp PRIVATE vgrasp_sim vgrasp_core_pcl spdlog::spdlog mujoco::mujoco)
target_compile_definitions(vgrasp PRIVATE VGRASP_SOURCE_DIR="${VGRASP_SOURCE_DIR}")
