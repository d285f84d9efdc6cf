# sim: MuJoCo world assembly, EGL rendering, virtual D435s, the simulated Backend.
add_library(vgrasp_sim
  src/object_pool.cc
  src/scene_config.cc
  src/depth_noise.cc
  src/world.cc
  src/egl_context.cc
  src/depth_camera.cc
  src/sim_backend.cc
  src/ground_truth.cc
  src/physics_label.cc
  src/training_data.cc
  src/arm_kinematics.cc
  src/arm_motion.cc
  src/grasp_execution.cc
  src/sim_round.cc
  src/oracle_scorer.cc
)
target_include_directories(vgrasp_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vgrasp_sim
  PUBLIC vgrasp_core vgrasp_bench
  PRIVATE mujoco::mujoco yaml-cpp assimp::assimp OpenGL::EGL OpenGL::OpenGL Threads::Threads
          ${HDF5_C_LIBRARIES} ${OMPL_LIBRARIES})
target_include_directories(vgrasp_sim PRIVATE ${HDF5_C_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
