<!-- The planner alone: OctoMap environment, footstep RRT over the swept-volume action set, replanner.
     Topics (namespace ns, default /replan):
       in:  obstacles_3d (Obstacles3D), points (PointCloud2, in any frame tf connects to the map), goal (Goal),
            /move_base_simple/goal (PoseStamped, rviz 2D Nav Goal), start (StartSignal), controller/state
            (ControllerState), server/status (ServerStatus), floor_zones (FloorZones), /tf and /tf_static
       out: planner/trajectory (LowerBodyTrajectory, to the server), footsteps (Footsteps, latched),
            planner/status (PlannerStatus, latched), planner/swept_volumes and planner/occupied_cells (MarkerArray) -->
<launch>
  <arg name="ns" default="replan"/>
  <arg name="config" default="$(find replan_bringup)/config/planner.yaml"/>
  <arg name="robot" default="hrp2c"/>
  <arg name="required" default="true"/>       <!-- false: the stack survives the planner's death (tests) -->
  <arg name="extra_config" default=""/>   <!-- a YAML loaded after config: a scene's overrides -->
  <arg name="launch_prefix" default=""/>  <!-- e.g. run it on another host or network namespace -->
  <!-- Feet centre where the robot stands at the start (map frame); empty: config's ~start -->
  <arg name="start_x" default=""/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_yaw" default="0.0"/>
  <group ns="$(arg ns)">
    <node pkg="replan_planner" type="planner" name="planner" output="screen" required="$(arg required)"
          launch-prefix="$(arg launch_prefix)">
      <rosparam command="load" file="$(arg config)"/>
      <rosparam if="$(eval extra_config != '')" command="load" file="$(arg extra_config)"/>
      <param name="robot" value="$(arg robot)"/>
      <rosparam if="$(eval start_x != '')" param="start" subst_value="true">[$(arg start_x), $(arg start_y), $(arg start_yaw)]</rosparam>
    </node>
  </group>
</launch>
