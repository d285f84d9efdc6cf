# sim: the simulator — physics (settling, execution through the arm's actuators), EGL rendering,
# virtual D435s and their noise, ground truth, physics labels, training data, the simulated
# Backend. Built on the world model (world_model/).
add_library(vgrasp_sim
  src/depth_noise.cc
  src/world.cc
  src/egl_context.cc
  src/depth_camera.cc
  src/sim_backend.cc
  src/ground_truth.cc
  src/physics_label.cc
  src/training_data.cc
  src/grasp_execution.cc
  src/sim_round.cc
  src/oracle_scorer.cc
  src/run_config.cc
)
target_include_directories(vgrasp_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vgrasp_sim
  PUBLIC vgrasp_core vgrasp_bench vgrasp_world_model
  PRIVATE mujoco::mujoco OpenGL::EGL OpenGL::OpenGL Threads::Threads ${HDF5_C_LIBRARIES})
target_include_directories(vgrasp_sim PRIVATE ${HDF5_C_INCLUDE_DIRS})
