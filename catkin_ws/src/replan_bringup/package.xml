<?xml version="1.0"?>
<package format="2">
  <name>replan_bringup</name>
  <version>0.1.0</version>
  <description>Launch files, parameters and demo scenarios of Replan.</description>
  <maintainer email="dev@replan.invalid">Replan developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>replan_core</depend>
  <depend>replan_planner</depend>
  <depend>replan_server</depend>
  <depend>replan_control</depend>
  <depend>replan_bullet_sim</depend>
  <depend>replan_description</depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>interactive_markers</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>rostest</test_depend>
</package>
