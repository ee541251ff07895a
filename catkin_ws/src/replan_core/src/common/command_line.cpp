#include "replan_core/common/command_line.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace replan {

namespace {

bool parseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0' || errno == ERANGE) return false;
  *out = v;
  return true;
}

bool parseInteger(const std::string& s, int64_t lo, int64_t hi, int64_t* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE || v < lo || v > hi) return false;
  *out = v;
  return true;
}

template <typename Int>
std::function<bool(const std::string&)> integerSetter(Int* target) {
  return [target](const std::string& s) {
    int64_t v = 0;
    if (!parseInteger(s, std::numeric_limits<Int>::min(), std::numeric_limits<Int>::max(), &v)) return false;
    *target = static_cast<Int>(v);
    return true;
  };
}

std::string numberText(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

CommandLine::CommandLine(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

CommandLine& CommandLine::add(Option o) {
  options_.push_back(std::move(o));
  return *this;
}

CommandLine& CommandLine::option(const std::string& name, std::string* target, const std::string& meta,
                                 const std::string& help) {
  return add({name, meta, help, *target, true, [target](const std::string& s) {
                *target = s;
                return true;
              }});
}

CommandLine& CommandLine::option(const std::string& name, double* target, const std::string& meta,
                                 const std::string& help) {
  return add(
      {name, meta, help, numberText(*target), true, [target](const std::string& s) { return parseDouble(s, target); }});
}

CommandLine& CommandLine::option(const std::string& name, int* target, const std::string& meta,
                                 const std::string& help) {
  return add({name, meta, help, std::to_string(*target), true, integerSetter(target)});
}

CommandLine& CommandLine::option(const std::string& name, int64_t* target, const std::string& meta,
                                 const std::string& help) {
  return add({name, meta, help, std::to_string(*target), true, integerSetter(target)});
}

CommandLine& CommandLine::option(const std::string& name, uint32_t* target, const std::string& meta,
                                 const std::string& help) {
  return add({name, meta, help, std::to_string(*target), true, integerSetter(target)});
}

CommandLine& CommandLine::option(const std::string& name, bool* target, const std::string& meta,
                                 const std::string& help) {
  return add({name, meta, help, *target ? "true" : "false", true, [target](const std::string& s) {
                if (s != "true" && s != "false") return false;
                *target = s == "true";
                return true;
              }});
}

CommandLine& CommandLine::option(const std::string& name, std::vector<double>* target, const std::string& meta,
                                 const std::string& help) {
  std::string text;
  for (double v : *target) text += (text.empty() ? "" : ",") + numberText(v);
  return add({name, meta, help, text, true, [target](const std::string& s) {
                std::vector<double> values;
                std::stringstream ss(s);
                std::string item;
                while (std::getline(ss, item, ',')) {
                  double v = 0.0;
                  if (!parseDouble(item, &v)) return false;
                  values.push_back(v);
                }
                if (values.empty()) return false;
                *target = values;
                return true;
              }});
}

CommandLine& CommandLine::repeated(const std::string& name, std::vector<std::string>* target, const std::string& meta,
                                   const std::string& help) {
  return add({name, meta, help + " (repeatable)", "", true, [target](const std::string& s) {
                target->push_back(s);
                return true;
              }});
}

CommandLine& CommandLine::flag(const std::string& name, bool* target, const std::string& help) {
  return add({name, "", help, "", false, [target](const std::string&) {
                *target = true;
                return true;
              }});
}

CommandLine& CommandLine::positional(const std::string& meta, std::string* target, const std::string& help,
                                     bool required) {
  positionals_.push_back({meta, help, required, [target](const std::string& s) {
                            *target = s;
                            return true;
                          }});
  return *this;
}

CommandLine& CommandLine::positional(const std::string& meta, double* target, const std::string& help, bool required) {
  positionals_.push_back({meta, help + " (default " + numberText(*target) + ")", required,
                          [target](const std::string& s) { return parseDouble(s, target); }});
  return *this;
}

const CommandLine::Option* CommandLine::find(const std::string& name) const {
  for (const Option& o : options_)
    if (o.name == name) return &o;
  return nullptr;
}

bool CommandLine::given(const std::string& name) const {
  for (const std::string& g : given_)
    if (g == name) return true;
  return false;
}

CommandLine::Result CommandLine::parse(int argc, const char* const* argv, std::string* error) {
  size_t next_positional = 0;
  given_.clear();
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h" || a == "--help") return Result::kHelp;
    if (a.size() > 1 && a[0] == '-') {
      std::string value;
      bool inline_value = false;
      const size_t eq = a.find('=');
      if (a.compare(0, 2, "--") == 0 && eq != std::string::npos) {
        value = a.substr(eq + 1);
        a.resize(eq);
        inline_value = true;
      }
      const Option* o = find(a);
      if (!o) {
        *error = "unknown option " + a;
        return Result::kError;
      }
      given_.push_back(a);
      if (!o->takes_value) {
        if (inline_value) {
          *error = a + " takes no value";
          return Result::kError;
        }
        o->set("");
        continue;
      }
      if (!inline_value) {
        if (i + 1 >= argc) {
          *error = a + " needs a value (" + o->meta + ")";
          return Result::kError;
        }
        value = argv[++i];
      }
      if (!o->set(value)) {
        *error = "bad value '" + value + "' for " + a + " (" + o->meta + ")";
        return Result::kError;
      }
      continue;
    }
    if (next_positional >= positionals_.size()) {
      *error = "unexpected argument " + a;
      return Result::kError;
    }
    const Positional& p = positionals_[next_positional++];
    if (!p.set(a)) {
      *error = "bad value '" + a + "' for " + p.meta;
      return Result::kError;
    }
  }
  for (size_t p = next_positional; p < positionals_.size(); ++p) {
    if (positionals_[p].required) {
      *error = positionals_[p].meta + " is required";
      return Result::kError;
    }
  }
  return Result::kOk;
}

std::string CommandLine::usage() const {
  std::ostringstream os;
  os << "usage: " << program_;
  for (const Positional& p : positionals_) os << (p.required ? " " + p.meta : " [" + p.meta + "]");
  if (!options_.empty()) os << " [options]";
  os << "\n";
  if (!summary_.empty()) os << summary_ << "\n";
  auto line = [&os](const std::string& left, const std::string& help) {
    os << "  " << left;
    for (size_t i = left.size(); i < 24; ++i) os << ' ';
    os << ' ' << help << "\n";
  };
  for (const Positional& p : positionals_) line(p.meta, p.help);
  for (const Option& o : options_)
    line(o.meta.empty() ? o.name : o.name + " " + o.meta,
         o.help + (o.default_text.empty() || o.help.find("default") != std::string::npos
                       ? ""
                       : " (default " + o.default_text + ")"));
  line("-h, --help", "this text");
  return os.str();
}

int CommandLine::run(int argc, const char* const* argv, int error_status) {
  std::string error;
  switch (parse(argc, argv, &error)) {
    case Result::kOk:
      return -1;
    case Result::kHelp:
      std::fputs(usage().c_str(), stdout);
      return 0;
    case Result::kError:
      break;
  }
  return fail(error, error_status);
}

int CommandLine::fail(const std::string& why, int error_status) const {
  std::fprintf(stderr, "%s: %s\n%s", program_.c_str(), why.c_str(), usage().c_str());
  return error_status;
}

}  // namespace replan
