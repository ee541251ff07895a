<!-- The 200 Hz controller alone (Algorithm 1), e.g. next to a real robot's interface or the simulator.
     Topics (namespace ns, default /replan):
       in:  trajectory (replan_msgs/LowerBodyTrajectory, from the server), start (replan_msgs/StartSignal),
            measured_state (replan_msgs/MeasuredState: feeds a stabilizer; in lockstep each one is the loop's tick)
       out: joint_command (replan_msgs/JointCommand, 200 Hz), controller/state (replan_msgs/ControllerState),
            /diagnostics -->
<launch>
  <arg name="ns" default="replan"/>
  <arg name="config" default="$(find replan_bringup)/config/controller.yaml"/>
  <arg name="robot" default="hrp2c"/>
  <arg name="start_x" default="0.0"/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_yaw" default="0.0"/>
  <!-- true: a lockstep simulator's boundaries drive the loop (use_sim_time); they come with the measured state, so
       the node's own ROS time, which only stamps its reports, follows /clock_display (20 Hz) instead of /clock. -->
  <arg name="lockstep" default="false"/>
  <group ns="$(arg ns)">
    <node pkg="replan_control" type="controller" name="controller" output="screen" required="true">
      <remap if="$(arg lockstep)" from="/clock" to="/clock_display"/>
      <rosparam command="load" file="$(arg config)"/>
      <param name="robot" value="$(arg robot)"/>
      <param name="start_x" value="$(arg start_x)"/>
      <param name="start_y" value="$(arg start_y)"/>
      <param name="start_yaw" value="$(arg start_yaw)"/>
    </node>
  </group>
</launch>
