<?xml version="1.0"?>
<package format="2">
  <name>replan_core</name>
  <version>0.1.0</version>
  <description>
    ROS-free core of Replan: robot model, walking pattern generator, 3D environment, swept volumes,
    RRT footstep planner and replanner. Also the thin ROS planner node and command-line tools.
  </description>
  <maintainer email="dev@replan.invalid">Replan developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>replan_msgs</depend>
  <depend>replan_description</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>eigen</depend>
  <depend>ompl</depend>
  <depend>libfcl-dev</depend>
  <depend>octomap</depend>
  <depend>urdfdom</depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
</package>
