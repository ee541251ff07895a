#!/usr/bin/env bash
# Re-records replay_short.bag: one closed-loop run of replay_short.yaml in the simulator (demo.launch,
# record:=true), kept to the topics replay.launch plays and bz2-compressed (about 150 kB instead of 30 MB).
# Usage (sourced workspace): make_replay_bag.sh [OUT.bag]
# The run must be in real time: on a loaded machine give the simulator SCHED_FIFO (chrt -f -p 5 PID) once it runs.
# The committed bag comes from a run in which the robot fell after 25 steps (the gait's physics, not the planner's
# inputs, which are what the replay uses); hence no check of reached_goal here.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="$(readlink -m "${1:-$here/replay_short.bag}")"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
port=$((12000 + RANDOM % 4000))
ROS_MASTER_URI="http://localhost:$port" roslaunch -p "$port" replan_bringup demo.launch \
  scenario:="$here/replay_short.yaml" record:=true bag:="$tmp/full.bag" result:="$tmp/run.json" rviz:=false \
  interactive:=false planner_config:="$here/replay_short_planner.yaml" >"$tmp/launch.log" 2>&1 || true
[ -s "$tmp/run.json" ] || { tail -30 "$tmp/launch.log"; echo "make_replay_bag: the run wrote no result" >&2; exit 1; }
cat "$tmp/run.json"; echo
rosbag filter "$tmp/full.bag" "$out" "topic in ('/replan/obstacles_3d', '/replan/goal', '/replan/start', \
'/replan/start_request', '/replan/floor_zones', '/replan/controller/state', '/replan/mocap/obstacles_3d', \
'/move_base_simple/goal')"
rosbag compress -q "$out" && rm -f "${out%.bag}.orig.bag"
ls -la "$out"
