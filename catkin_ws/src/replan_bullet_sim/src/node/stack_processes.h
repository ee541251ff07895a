/// @file
/// The processes of the running ROS stack: every node the master knows, with its pid (the node's getPid), for the
/// CPU budget of a run. Blocking XML-RPC calls: the window opens off the physics loop; it closes on it once the run
/// has ended (the simulation then only shows the end).
#pragma once

#include <map>
#include <string>

namespace replan {
namespace sim {

/// Node name -> pid, for the nodes whose URI is on this machine; a node on another host, or one that does not answer,
/// gets pid -1.
std::map<std::string, int> stackProcesses();

}  // namespace sim
}  // namespace replan
