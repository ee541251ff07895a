<?xml version="1.0"?>
<package format="2">
  <name>replan_control</name>
  <version>0.1.0</version>
  <description>Replan 200 Hz controller: the paper's Algorithm 1 with a preallocated trajectory buffer and replacement semantics.</description>
  <maintainer email="dev@replan.invalid">Replan developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>replan_msgs</depend>
  <depend>replan_core</depend>
  <depend>replan_ros</depend>
  <depend>sensor_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>eigen</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>roslib</test_depend>
</package>
