/// @file
/// The one JSON string writer of the tools, benchmarks and result files (they print their JSON by hand).
#pragma once

#include <string>

namespace replan {

/// `s` as a JSON string literal: quoted, with '"' and '\' escaped and control characters as \u00XX.
std::string jsonString(const std::string& s);

}  // namespace replan
