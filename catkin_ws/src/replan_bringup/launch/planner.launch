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
  <group ns="$(arg ns)">
    <node pkg="replan_core" type="planner" name="planner" output="screen" required="$(arg required)">
      <rosparam command="load" file="$(arg config)"/>
      <param name="robot" value="$(arg robot)"/>
    </node>
  </group>
</launch>
