<!-- The whole stack for the end-to-end rostests (tests/system/*.test): demo.launch in lockstep, headless, without
     a bag, the simulator kept running after the run ends so that the check node reads its result.
     Lockstep: the simulator publishes /clock, waits at each 5 ms boundary for the controller's command of that
     cycle and runs at most lockstep_speed times real time, so the outcome does not depend on the machine's load
     (the controller's lateness is then measured on the simulated clock). -->
<launch>
  <arg name="scenario"/>
  <arg name="result"/>
  <arg name="lockstep" default="true"/>
  <arg name="lockstep_speed" default="1.0"/>
  <arg name="planner_required" default="true"/>
  <include file="$(find replan_bringup)/launch/demo.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="result" value="$(arg result)"/>
    <arg name="headless" value="true"/>
    <arg name="rviz" value="false"/>
    <arg name="record" value="false"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="lockstep_speed" value="$(arg lockstep_speed)"/>
    <arg name="shutdown_on_end" value="false"/>
    <arg name="planner_required" value="$(arg planner_required)"/>
    <arg name="start_delay" value="2.0"/>
  </include>
</launch>
