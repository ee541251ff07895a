<!-- The planner alone: OctoMap environment, footstep RRT over the swept-volume action set, replanner.
     Topics (namespace ns, default /replan):
       in:  obstacles_3d (Obstacles3D), points (PointCloud2), goal (Goal), /move_base_simple/goal (PoseStamped,
            rviz 2D Nav Goal), start (StartSignal), controller/state (ControllerState), server/status (ServerStatus),
            obstacles_2d (FloorZones)
       out: planner/trajectory (LowerBodyTrajectory, to the server), footsteps (Footsteps, latched),
            planner/status (PlannerStatus, latched), planner/swept_volumes and planner/occupied_cells (MarkerArray) -->
<launch>
  <arg name="ns" default="replan"/>
  <arg name="config" default="$(find replan_bringup)/config/planner.yaml"/>
  <arg name="robot" default="hrp2c"/>
  <arg name="required" default="true"/>       <!-- false: the stack survives the planner's death (tests) -->
  <arg name="extra_config" default=""/>   <!-- a YAML loaded after config: a scene's overrides -->
  <arg name="launch_prefix" default=""/>  <!-- e.g. run it on another host or network namespace -->
  <group ns="$(arg ns)">
    <node pkg="replan_core" type="planner" name="planner" output="screen" required="$(arg required)"
          launch-prefix="$(arg launch_prefix)">
      <rosparam command="load" file="$(arg config)"/>
      <rosparam if="$(eval extra_config != '')" command="load" file="$(arg extra_config)"/>
      <param name="robot" value="$(arg robot)"/>
    </node>
  </group>
</launch>
