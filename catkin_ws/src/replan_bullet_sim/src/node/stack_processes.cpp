#include "stack_processes.h"

#include <ros/master.h>
#include <ros/network.h>
#include <ros/this_node.h>
#include <xmlrpcpp/XmlRpc.h>

#include <string>
#include <vector>

namespace replan {
namespace sim {

namespace {

// "http://host:port/" -> host, port; false for anything else.
bool splitUri(const std::string& uri, std::string* host, int* port) {
  const std::string scheme = "http://";
  if (uri.compare(0, scheme.size(), scheme) != 0) return false;
  const size_t colon = uri.find(':', scheme.size());
  if (colon == std::string::npos) return false;
  *host = uri.substr(scheme.size(), colon - scheme.size());
  *port = std::atoi(uri.c_str() + colon + 1);
  return !host->empty() && *port > 0;
}

bool onThisMachine(const std::string& host) {
  return host == ros::network::getHost() || host == "localhost" || host.compare(0, 4, "127.") == 0;
}

int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return -1;
  std::string host;
  int port = 0;
  if (payload.getType() != XmlRpc::XmlRpcValue::TypeString || !splitUri(payload, &host, &port) || !onThisMachine(host))
    return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), port, "/");
  XmlRpc::XmlRpcValue call, answer;
  call[0] = ros::this_node::getName();
  // getPid answers [code, status message, pid] (ROS slave API).
  if (!client.execute("getPid", call, answer) || answer.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      answer.size() < 3 || answer[2].getType() != XmlRpc::XmlRpcValue::TypeInt)
    return -1;
  return static_cast<int>(answer[2]);
}

}  // namespace

std::map<std::string, int> stackProcesses() {
  std::vector<std::string> nodes;
  std::map<std::string, int> out;
  if (!ros::master::getNodes(nodes)) return out;
  for (const std::string& node : nodes) out[node] = nodePid(node);
  return out;
}

}  // namespace sim
}  // namespace replan
