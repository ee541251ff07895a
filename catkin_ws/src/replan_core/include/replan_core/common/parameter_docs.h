/// @file
/// docs/PARAMETERS.md from the parameter tables: each node's section is generated from the tables it reads, and a
/// gtest of the node's package fails when the file's section differs (REPLAN_WRITE_PARAMETER_DOCS=1 rewrites it).
#pragma once

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace replan {

/// The text between "<!-- begin parameters: name -->" and "<!-- end parameters: name -->" in `doc` ("" if absent).
inline std::string parameterDocSection(const std::string& doc, const std::string& name) {
  const std::string begin = "<!-- begin parameters: " + name + " -->\n", end = "<!-- end parameters: " + name + " -->";
  const size_t b = doc.find(begin), e = doc.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) return "";
  return doc.substr(b + begin.size(), e - b - begin.size());
}

/// `doc` with the section `name` replaced by `body` (appended when absent).
inline std::string withParameterDocSection(const std::string& doc, const std::string& name, const std::string& body) {
  const std::string begin = "<!-- begin parameters: " + name + " -->\n", end = "<!-- end parameters: " + name + " -->";
  const size_t b = doc.find(begin), e = doc.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) return doc + "\n" + begin + body + end + "\n";
  return doc.substr(0, b + begin.size()) + body + doc.substr(e);
}

/// Compares the section `name` of the file at `path` with `body`; with REPLAN_WRITE_PARAMETER_DOCS=1 in the
/// environment it writes `body` there instead. False (and why) when they differ or the file cannot be read.
inline bool checkParameterDoc(const std::string& path, const std::string& name, const std::string& body,
                              std::string* why) {
  std::ifstream in(path);
  std::stringstream doc;
  doc << in.rdbuf();
  const char* write = std::getenv("REPLAN_WRITE_PARAMETER_DOCS");
  if (write && std::string(write) == "1") {
    std::ofstream(path) << withParameterDocSection(doc.str(), name, body);
    return true;
  }
  if (parameterDocSection(doc.str(), name) == body) return true;
  *why = path + ": the section '" + name +
         "' differs from the parameter tables; regenerate it with REPLAN_WRITE_PARAMETER_DOCS=1 and this test";
  return false;
}

}  // namespace replan
