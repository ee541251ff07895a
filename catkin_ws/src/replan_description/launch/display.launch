<launch>
  <!-- Shows a robot model in rviz through robot_state_publisher, standing at its nominal posture. -->
  <arg name="robot" default="hrp2c"/>
  <arg name="rviz" default="true"/>
  <param name="robot_description" command="$(find replan_description)/scripts/robot_description.py $(arg robot)"/>
  <node name="model_posture_publisher" pkg="replan_description" type="posture_publisher.py" output="screen">
    <param name="config" command="$(find replan_description)/scripts/robot_description.py --config-path $(arg robot)"/>
  </node>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher"/>
  <node name="rviz" pkg="rviz" type="rviz" args="-d $(find replan_description)/../../../rviz_configs/model.rviz" if="$(arg rviz)"/>
</launch>
