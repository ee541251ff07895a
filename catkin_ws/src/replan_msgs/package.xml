<?xml version="1.0"?>
<package format="2">
  <name>replan_msgs</name>
  <version>0.1.0</version>
  <description>Messages of the Replan real-time footstep replanning suite: trajectories, obstacles, footsteps, status.</description>
  <maintainer email="dev@replan.invalid">Replan developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>roscpp</test_depend>
</package>
