<!-- The whole stack on one machine: Bullet simulator, server, 200 Hz controller, planner,
     robot_state_publisher, and optionally rviz and a bag.

       roslaunch replan_bringup demo.launch scenario:=/path/scene.yaml rviz:=true record:=true

     For a real robot start the parts alone instead: server.launch, controller.launch, planner.launch
     (and the robot's own interface in place of sim.launch). -->
<launch>
  <arg name="scenario" default="$(find replan_bringup)/scenarios/demo.yaml"/>
  <!-- A robot name or config path, for every node; ./replan run passes the scenario's robot: -->
  <arg name="robot" default="hrp2c"/>
  <arg name="headless" default="true"/>          <!-- false: a display is there; rviz starts unless rviz:=false -->
  <arg name="rviz" default="$(eval str(headless).lower() in ('false', '0'))"/>
  <arg name="record" default="false"/>
  <arg name="bag" default="$(env HOME)/.ros/replan_demo.bag"/>
  <arg name="result" default=""/>                <!-- run result JSON written by the simulator at the end -->
  <arg name="camera" default=""/>                <!-- "", "true", "false": override the scenario's depth camera -->
  <arg name="auto_start" default="true"/>        <!-- send the start signal once everything is up -->
  <arg name="start_delay" default="4.0"/>        <!-- s after launch -->
  <!-- The scenario's start (feet centre, map frame), for the controller and the planner; the simulator places the
       robot there from the scenario itself. ./replan run and demo pass it. -->
  <arg name="start_x" default="0.0"/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_yaw" default="0.0"/>
  <arg name="ns" default="replan"/>
  <!-- true: simulated time (/clock), paced at lockstep_speed x real time, waits for the controller's command at every
       5 ms; a machine that cannot keep up slows the run down instead of letting the physics lag behind the
       controller (on wall clock a loaded machine makes the robot fall). false: each on the wall clock. -->
  <arg name="lockstep" default="true"/>
  <arg name="lockstep_speed" default="1.0"/>     <!-- lockstep at most this times real time (0 = unpaced) -->
  <arg name="shutdown_on_end" default="true"/>   <!-- the simulator exits 1 s after the run ends -->
  <arg name="planner_required" default="true"/>  <!-- false: the rest keeps running when the planner dies -->
  <arg name="planner_config" default=""/>        <!-- a YAML of planner parameters over config/planner.yaml -->
  <arg name="planner_prefix" default=""/>        <!-- launch-prefix of the planner (another host, a netns) -->
  <arg name="interactive" default="true"/>       <!-- interactive markers that drag the obstacles in rviz -->
  <arg name="rviz_args" default="--disable-anti-aliasing"/>  <!-- more rviz command-line options -->

  <include file="$(find replan_bringup)/launch/sim.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="robot" value="$(arg robot)"/>
    <arg name="robot_override" value="$(arg robot)"/>
    <arg name="camera" value="$(arg camera)"/>
    <arg name="result" value="$(arg result)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="lockstep_speed" value="$(arg lockstep_speed)"/>
    <arg name="shutdown_on_end" value="$(arg shutdown_on_end)"/>
  </include>

  <!-- The server relays the simulator's motion capture (mocap/obstacles_3d) to the planner. -->
  <include file="$(find replan_bringup)/launch/server.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="robot" value="$(arg robot)"/>
  </include>

  <include file="$(find replan_bringup)/launch/controller.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="robot" value="$(arg robot)"/>
    <arg name="start_x" value="$(arg start_x)"/>
    <arg name="start_y" value="$(arg start_y)"/>
    <arg name="start_yaw" value="$(arg start_yaw)"/>
  </include>

  <!-- The planner reads the floor zones the simulator publishes and the head camera's cloud (points). -->
  <include file="$(find replan_bringup)/launch/planner.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="robot" value="$(arg robot)"/>
    <arg name="required" value="$(arg planner_required)"/>
    <arg name="launch_prefix" value="$(arg planner_prefix)"/>
    <arg name="extra_config" value="$(arg planner_config)"/>
    <arg name="start_x" value="$(arg start_x)"/>
    <arg name="start_y" value="$(arg start_y)"/>
    <arg name="start_yaw" value="$(arg start_yaw)"/>
  </include>

  <group ns="$(arg ns)">
    <node if="$(arg auto_start)" pkg="replan_bringup" type="send_start.py" name="starter" output="screen">
      <param name="delay" value="$(arg start_delay)"/>
    </node>
    <!-- The nodes that only draw follow the simulated clock at 20 Hz (/clock_display), not at 200 Hz. -->
    <node pkg="replan_bringup" type="monitor_markers.py" name="monitor_markers">
      <remap if="$(arg lockstep)" from="/clock" to="/clock_display"/>
      <param name="robot_config" command="$(find replan_description)/scripts/robot_description.py --config-path $(arg robot)"/>
      <!-- the status text floats above the robot's head (base frame), in demo.rviz's view that follows the robot -->
      <param name="text_z" value="1.3"/>
    </node>
    <!-- Dragging an obstacle in rviz overrides its pose in the simulator; the planner replans on it. -->
    <node if="$(arg interactive)" pkg="replan_bringup" type="obstacle_markers.py" name="obstacle_markers">
      <remap if="$(arg lockstep)" from="/clock" to="/clock_display"/>
    </node>
  </group>

  <!-- Anti-aliasing multiplies the pixels a software renderer (Mesa's llvmpipe: no GPU, Xvfb) fills per frame; off, rviz
       draws the demo twice as fast there. A GPU does not need it off: rviz_args:="". -->
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find replan_bringup)/../../../rviz_configs/demo.rviz $(arg rviz_args)"/>

  <node if="$(arg record)" pkg="rosbag" type="record" name="recorder"
        args="-O $(arg bag) /tf /tf_static /joint_states /diagnostics /move_base_simple/goal
              -e '/$(arg ns)/.*'"/>
</launch>
