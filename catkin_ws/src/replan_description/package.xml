<?xml version="1.0"?>
<package format="2">
  <name>replan_description</name>
  <version>0.1.0</version>
  <description>Robot models of Replan: the HRP-2-class humanoid hrp2c, a small test biped, and their walking configs.</description>
  <maintainer email="dev@replan.invalid">Replan developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
</package>
