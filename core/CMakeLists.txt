# core: the grasp detection method. Never includes MuJoCo or anything of sim/ (DESIGN.md §2).
add_library(vgrasp_core
  src/frame.cc
  src/cloud.cc
  src/atomic_file.cc
  src/file_hash.cc
  src/frame_io.cc
  src/point_types.cc
  src/vcloud.cc
  src/occupancy_map.cc
  src/completeness.cc
  src/point_grid.cc
  src/candidates.cc
  src/hand_clearance.cc
  src/visibility_filter.cc
  src/perception.cc
  src/pictures.cc
  src/grasp_image.cc
  src/classifier.cc
  src/grasp_scorer.cc
  src/kinematics.cc
  src/grasp_motion.cc
  src/cost_function.cc
  src/detection_trace.cc
  src/detector.cc
  src/worker_processes.cc
  src/background.cc
)
target_include_directories(vgrasp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vgrasp_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE octomap octomath nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs opencv_dnn)

# PCL lives in its own small library so its heavy headers reach only these translation units.
add_library(vgrasp_core_pcl src/pcd_io.cc)
target_link_libraries(vgrasp_core_pcl PUBLIC vgrasp_core PRIVATE pcl_common pcl_io)
target_include_directories(vgrasp_core_pcl PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(vgrasp_core_pcl PRIVATE ${PCL_DEFINITIONS})
