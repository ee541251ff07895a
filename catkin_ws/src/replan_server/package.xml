<?xml version="1.0"?>
<package format="2">
  <name>replan_server</name>
  <version>0.1.0</version>
  <description>Replan server: validates and buffers the planner's trajectories for the 200 Hz controller, relays obstacles and the start signal, publishes visualization flows.</description>
  <maintainer email="dev@replan.invalid">Replan developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>replan_msgs</depend>
  <depend>replan_core</depend>
  <depend>replan_ros</depend>
  <depend>replan_control</depend>
  <depend>eigen</depend>
  <depend>visualization_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
</package>
