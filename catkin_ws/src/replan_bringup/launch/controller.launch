<!-- The 200 Hz controller alone (Algorithm 1), e.g. next to a real robot's interface or the simulator.
     Topics (namespace ns, default /replan):
       in:  trajectory (replan_msgs/LowerBodyTrajectory, from the server), start (replan_msgs/StartSignal),
            measured_state (replan_msgs/MeasuredState, optional, feeds a stabilizer)
       out: joint_command (replan_msgs/JointCommand, 200 Hz), controller/state (replan_msgs/ControllerState),
            /diagnostics -->
<launch>
  <arg name="ns" default="replan"/>
  <arg name="config" default="$(find replan_bringup)/config/controller.yaml"/>
  <arg name="robot" default="hrp2c"/>
  <arg name="start_x" default="0.0"/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_yaw" default="0.0"/>
  <group ns="$(arg ns)">
    <node pkg="replan_control" type="controller" name="controller" output="screen" required="true">
      <rosparam command="load" file="$(arg config)"/>
      <param name="robot" value="$(arg robot)"/>
      <param name="start_x" value="$(arg start_x)"/>
      <param name="start_y" value="$(arg start_y)"/>
      <param name="start_yaw" value="$(arg start_yaw)"/>
    </node>
  </group>
</launch>
