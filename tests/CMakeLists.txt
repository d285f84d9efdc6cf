find_package(GTest 1.12 REQUIRED CONFIG)
include(GoogleTest)

function(vgrasp_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main vgrasp_sim vgrasp_core_pcl mujoco::mujoco)
  target_compile_definitions(${name} PRIVATE VGRASP_SOURCE_DIR="${VGRASP_SOURCE_DIR}")
  # EGL needs no display; every suite can run headless under ctest.
  set(env "")
  if(VGRASP_SANITIZE AND name STREQUAL "test_render")
    # Mesa's llvmpipe driver leaks 112 bytes that LeakSanitizer reports from an already unloaded
    # module (no name to suppress by); leak checking stays on for every other suite.
    set(env ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${env})
endfunction()

vgrasp_test(test_core core/test_frame_cloud.cc core/test_point_types.cc core/test_vcloud_map.cc core/test_candidates_filters.cc core/test_classifier.cc)
vgrasp_test(test_noise sim/test_depth_noise.cc)
vgrasp_test(test_robot sim/test_robot_model.cc)
vgrasp_test(test_world sim/test_world.cc)
vgrasp_test(test_render sim/test_render.cc)
vgrasp_test(test_bad_input sim/test_bad_input.cc)
vgrasp_test(test_ground_truth sim/test_ground_truth.cc)
vgrasp_test(test_physics_label sim/test_physics_label.cc)
vgrasp_test(test_training_data sim/test_training_data.cc)
target_link_libraries(test_training_data PRIVATE ${HDF5_C_LIBRARIES})
target_include_directories(test_training_data PRIVATE ${HDF5_C_INCLUDE_DIRS})
