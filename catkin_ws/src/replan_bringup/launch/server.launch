<!-- The server alone: validates the planner's trajectories for the controller and relays the flows.
     Topics (namespace ns, default /replan):
       in:  planner/trajectory (LowerBodyTrajectory), controller/state (ControllerState),
            mocap/obstacles_3d (Obstacles3D: motion capture, the simulator's, or a robot's localization of the
            obstacles), start_request (StartSignal), floor_zones (FloorZones), goal (Goal), footsteps (Footsteps)
       out: trajectory (LowerBodyTrajectory, accepted only), server/status (ServerStatus, latched),
            obstacles_3d (Obstacles3D, for the planner), start (StartSignal, latched),
            server/markers (visualization_msgs/MarkerArray), /diagnostics -->
<launch>
  <arg name="ns" default="replan"/>
  <arg name="config" default="$(find replan_bringup)/config/server.yaml"/>
  <arg name="robot" default="hrp2c"/>
  <group ns="$(arg ns)">
    <node pkg="replan_server" type="server" name="server" output="screen" required="true">
      <rosparam command="load" file="$(arg config)"/>
      <param name="robot" value="$(arg robot)"/>
    </node>
  </group>
</launch>
