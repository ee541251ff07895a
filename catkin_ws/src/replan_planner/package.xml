<?xml version="1.0"?>
<package format="2">
  <name>replan_planner</name>
  <version>0.1.0</version>
  <description>
    The planner node (thin: parameters, messages and tf around replan_core's map, footstep planner and replanner),
    its ROS helpers, and the trajectory audit node that checks every emitted trajectory against the same world.
  </description>
  <maintainer email="dev@replan.invalid">Replan developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>replan_core</depend>
  <depend>replan_ros</depend>
  <depend>replan_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>diagnostic_msgs</depend>
  <depend>eigen</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
</package>
