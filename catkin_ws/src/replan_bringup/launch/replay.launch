<!-- Replays a recorded run (a bag from demo.launch record:=true) to reproduce what the planner did.

       roslaunch replan_bringup replay.launch bag:=/path/run.bag                      # the planner alone
       roslaunch replan_bringup replay.launch bag:=/path/run.bag mode:=stack scenario:=/path/scene.yaml

     mode:=planner (default): the planner alone, on the bag's clock (/use_sim_time). The bag plays what the planner
       read in the run: obstacles_3d, goal, start, floor_zones, the controller's timeline (controller/state), rviz
       goals (/move_base_simple/goal), and the depth camera's cloud (points) with /tf and /tf_static (the
       planner puts the cloud in the map through them) if they were recorded. The planner must start where the run
       started (planner.yaml's start). Bags recorded before the cloud's flow was named points carry it as
       sim/depth_points: the player remaps it, so that old bags replay as they ran.
     mode:=stack: the whole stack of demo.launch in real time, on the run's scenario. The bag plays the start
       request, rviz goals, and the motion-capture poses of the obstacles as pose overrides of the simulator
       (sim/obstacle_override), so obstacles move as they did in the run, dragged ones included. The goal and
       its changes come from the scenario, as in the run.
     In both modes a trajectory_audit node checks every trajectory the planner emits (collision-free against the
     obstacles, continuous) and publishes its counts on /replan/audit/summary. -->
<launch>
  <arg name="bag"/>
  <arg name="mode" default="planner"/>          <!-- planner | stack -->
  <arg name="scenario" default="$(find replan_bringup)/scenarios/demo.yaml"/>  <!-- mode:=stack: the run's -->
  <arg name="robot" default="hrp2c"/>
  <arg name="rate" default="1.0"/>              <!-- playback rate -->
  <arg name="delay" default="3.0"/>             <!-- s of wall time before playback: the nodes come up -->
  <arg name="audit" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="ns" default="replan"/>
  <arg name="planner_config" default=""/>      <!-- planner parameters over config/planner.yaml, as in the run -->
  <arg name="stack" value="$(eval mode == 'stack')"/>

  <group unless="$(arg stack)">
    <param name="/use_sim_time" value="true"/>
    <include file="$(find replan_bringup)/launch/planner.launch">
      <arg name="ns" value="$(arg ns)"/>
      <arg name="robot" value="$(arg robot)"/>
      <arg name="extra_config" value="$(arg planner_config)"/>
    </include>
    <!-- sim/depth_points: the depth cloud's name in bags recorded before it was points (old bags) -->
    <node pkg="rosbag" type="play" name="player" output="screen" required="false"
          args="--clock -d $(arg delay) -r $(arg rate) $(arg bag) --topics /$(arg ns)/obstacles_3d /$(arg ns)/goal
                /$(arg ns)/start /$(arg ns)/floor_zones /$(arg ns)/controller/state /$(arg ns)/points
                /$(arg ns)/sim/depth_points /tf /tf_static /move_base_simple/goal">
      <remap from="/$(arg ns)/sim/depth_points" to="/$(arg ns)/points"/>
    </node>
  </group>

  <group if="$(arg stack)">
    <include file="$(find replan_bringup)/launch/demo.launch">
      <arg name="ns" value="$(arg ns)"/>
      <arg name="scenario" value="$(arg scenario)"/>
      <arg name="robot" value="$(arg robot)"/>
      <arg name="auto_start" value="false"/>
      <arg name="lockstep" value="false"/>  <!-- the bag plays on the wall clock: the stack follows it -->
      <arg name="planner_config" value="$(arg planner_config)"/>
      <arg name="rviz" value="$(arg rviz)"/>
    </include>
    <node pkg="rosbag" type="play" name="player" output="screen" required="false"
          args="-d $(arg delay) -r $(arg rate) $(arg bag) --topics /$(arg ns)/start_request /$(arg ns)/mocap/obstacles_3d
                /move_base_simple/goal">
      <remap from="/$(arg ns)/mocap/obstacles_3d" to="/$(arg ns)/sim/obstacle_override"/>
    </node>
  </group>

  <group ns="$(arg ns)" if="$(arg audit)">
    <node pkg="replan_planner" type="trajectory_audit" name="trajectory_audit" output="screen">
      <!-- the planner's map resolution and frame -->
      <rosparam command="load" file="$(find replan_bringup)/config/planner.yaml"/>
      <rosparam if="$(eval planner_config != '')" command="load" file="$(arg planner_config)"/>
      <param name="robot" value="$(arg robot)"/>
    </node>
  </group>

  <node if="$(eval str(rviz).lower() in ('true', '1') and mode != 'stack')" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find replan_bringup)/../../../rviz_configs/demo.rviz --disable-anti-aliasing"/>
</launch>
