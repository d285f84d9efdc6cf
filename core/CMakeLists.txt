# core: the grasp detection method, the paper's steps I-VII and the detectors built from them.
# Links base only of vgrasp; never MuJoCo, PCL or anything of the simulator (docs/design.md, "Rooms").
add_library(vgrasp_core
  src/frame.cc
  src/cloud.cc
  src/point_types.cc
  src/vcloud.cc
  src/occupancy_map.cc
  src/completeness.cc
  src/point_grid.cc
  src/candidates.cc
  src/hand_clearance.cc
  src/visibility_filter.cc
  src/perception.cc
  src/grasp_image.cc
  src/classifier.cc
  src/onednn_net.cc
  src/grasp_scorer.cc
  src/kinematics.cc
  src/grasp_motion.cc
  src/cost_function.cc
  src/ranking.cc
  src/detection_trace.cc
  src/detector.cc
  src/background.cc
)
# oneDNN, step VI's runtime (src/onednn_net.h): the CPU library and its headers. Not through its
# CMake package, which Debian builds with a GPU runtime and which then asks for OpenCL's
# development files (only recommended by libdnnl-dev, and unused here).
find_library(DNNL_LIBRARY dnnl REQUIRED)
find_path(DNNL_INCLUDE_DIR oneapi/dnnl/dnnl.hpp REQUIRED)
target_include_directories(vgrasp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${DNNL_INCLUDE_DIR})
target_link_libraries(vgrasp_core PUBLIC vgrasp_base Eigen3::Eigen Threads::Threads PRIVATE octomap octomath nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs opencv_dnn ${DNNL_LIBRARY} gomp)

