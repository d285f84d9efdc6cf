#include <ros/ros.h>
#include <unistd.h>

#include <memory>
#include <mutex>

#include "vgrasp/bench/backend.h"
#include "vgrasp/hardware/ros_node.h"

namespace vgrasp::hardware {

void ensure_ros_node(const std::string& name, double timeout) {
  static std::mutex mu;
  static std::unique_ptr<ros::AsyncSpinner> spinner;
  std::lock_guard<std::mutex> lock(mu);
  if (spinner) return;
  if (!ros::isInitialized()) {
    int argc = 0;
    ros::init(argc, nullptr, name + "_" + std::to_string(getpid()),
              ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
  }
  ros::Time::init();
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (!ros::master::check()) {
    if (ros::WallTime::now() > end)
      throw bench::BackendFault("ROS: no master answers at " + ros::master::getURI() + " within " +
                                std::to_string(timeout) +
                                " s (start roscore or set ROS_MASTER_URI)");
    ros::WallDuration(0.1).sleep();
  }
  ros::start();
  spinner = std::make_unique<ros::AsyncSpinner>(2);
  spinner->start();
}

double ros_now() { return ros::Time::now().toSec(); }

}  // namespace vgrasp::hardware
