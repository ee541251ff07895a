<?xml version="1.0"?>
<package format="2">
  <name>replan_bullet_sim</name>
  <version>0.1.0</version>
  <description>Bullet-simulated humanoid built from the URDF, scripted obstacles, motion-capture emulation and depth camera.</description>
  <maintainer email="dev@replan.invalid">Replan developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>replan_msgs</depend>
  <depend>replan_core</depend>
  <depend>replan_ros</depend>
  <depend>replan_description</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>visualization_msgs</depend>
  <depend>eigen</depend>
  <depend>bullet</depend>
  <depend>assimp</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
</package>
