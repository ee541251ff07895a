<?xml version="1.0"?>
<package format="2">
  <name>replan_ros</name>
  <version>0.1.0</version>
  <description>
    The one ROS seam of Replan's nodes: the core's log sink on rosconsole, reading private parameters, header
    checks and the message conversions several nodes share (poses, points, obstacles, floor zones).
  </description>
  <maintainer email="dev@replan.invalid">Replan developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>replan_core</depend>
  <depend>replan_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>eigen</depend>
  <test_depend>gtest</test_depend>
</package>
