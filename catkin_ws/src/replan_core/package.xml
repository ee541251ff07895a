<?xml version="1.0"?>
<package format="2">
  <name>replan_core</name>
  <version>0.1.0</version>
  <description>
    ROS-free core of Replan: robot model, walking pattern generator, 3D environment, swept volumes,
    RRT footstep planner and replanner, and the command-line tools. No ROS: the nodes are in replan_planner and the
    other node packages, their ROS seam in replan_ros.
  </description>
  <maintainer email="dev@replan.invalid">Replan developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>replan_description</depend>
  <depend>eigen</depend>
  <depend>ompl</depend>
  <depend>libfcl-dev</depend>
  <depend>octomap</depend>
  <depend>urdfdom</depend>
  <depend>yaml-cpp</depend>
  <depend>assimp</depend>
  <depend>libqhull</depend>
  <test_depend>gtest</test_depend>
</package>
