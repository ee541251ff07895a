<!-- The Bullet-simulated humanoid and motion-capture room alone (replan_bullet_sim).
     Topics (namespace ns, default /replan):
       in:  joint_command (replan_msgs/JointCommand, 200 Hz from the controller), start (replan_msgs/StartSignal),
            planner/status, server/status, controller/state (for the run result), sim/obstacle_override
            (replan_msgs/Obstacles3D, map frame: ids and poses that hold obstacles in place of their script)
       out: /joint_states (sensor_msgs/JointState, joint_state_rate: 50 Hz), tf map->odom->base_link (+ robot_state_publisher: links,
            soles), measured_state (replan_msgs/MeasuredState, 200 Hz: each 5 ms boundary), mocap/obstacles_3d (replan_msgs/Obstacles3D,
            100 Hz), sim/contacts (replan_msgs/Contacts, 50 Hz), goal (replan_msgs/Goal), floor_zones
            (replan_msgs/FloorZones), sim/markers (visualization_msgs/MarkerArray), points
            (sensor_msgs/PointCloud2, when the camera is on), /clock (clock_rate, 100 Hz) and /clock_display
            (the same clock at display_clock_rate, for the nodes that only draw; lockstep only) -->
<launch>
  <arg name="ns" default="replan"/>
  <arg name="scenario" default="$(find replan_bringup)/scenarios/demo.yaml"/>
  <arg name="robot" default="hrp2c"/>          <!-- the URDF for robot_state_publisher: the scenario's robot -->
  <arg name="robot_override" default=""/>     <!-- non-empty: simulate this robot instead of the scenario's -->
  <arg name="config" default="$(find replan_bringup)/config/sim.yaml"/>
  <arg name="camera" default=""/>              <!-- "", "true" or "false": override the scenario's depth camera -->
  <arg name="lockstep" default="false"/>         <!-- true: /clock and use_sim_time; waits for each boundary command -->
  <arg name="lockstep_speed" default="1.0"/>     <!-- lockstep at most this times real time (0 = unpaced) -->
  <arg name="shutdown_on_end" default="true"/>   <!-- exit 1 s after the run ends (false: keep simulating) -->
  <arg name="wait_for_start" default="true"/>  <!-- false: scenario time starts with the node, not the start signal -->
  <arg name="result" default=""/>              <!-- path of the run result JSON -->
  <arg name="robot_state_publisher" default="true"/>
  <param if="$(arg lockstep)" name="/use_sim_time" value="true"/>
  <!-- The robot's URDF with the sole frames its config adds; a name or a robot config path -->
  <param name="robot_description" command="$(find replan_description)/scripts/robot_description.py $(arg robot)"/>
  <group ns="$(arg ns)">
    <node pkg="replan_bullet_sim" type="bullet_sim" name="bullet_sim" output="screen" required="true">
      <rosparam command="load" file="$(arg config)"/>
      <param name="scenario" value="$(arg scenario)"/>
      <param name="robot" value="$(arg robot_override)" type="str"/>
      <param name="camera/enabled" value="$(arg camera)" type="str"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="lockstep_speed" value="$(arg lockstep_speed)"/>
      <param name="shutdown_on_end" value="$(arg shutdown_on_end)"/>
      <param name="wait_for_start" value="$(arg wait_for_start)"/>
      <param name="result_path" value="$(arg result)"/>
    </node>
  </group>
  <node if="$(arg robot_state_publisher)" pkg="robot_state_publisher" type="robot_state_publisher"
        name="robot_state_publisher">
    <param name="publish_frequency" value="100.0"/>
  </node>
</launch>
