// The "--flag value" options of the DDS programs (planner, motor-controller, bench --dds):
// unknown flags and bad numbers are errors that exit with status 2.
#pragma once

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace cfswarm::dds {

class Options {
 public:
  Options(const std::vector<std::string>& args, const char* program, const char* help)
      : program_(program) {
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (args[i] == "--help" || args[i] == "-h") {
        std::fputs(help, stdout);
        help_ = true;
        return;
      }
      if (args[i].rfind("--", 0) != 0 || i + 1 >= args.size()) {
        Fail("expected '--option value', got '" + args[i] + "'");
      }
      values_[args[i].substr(2)] = args[i + 1];
      ++i;
    }
  }
  bool help() const { return help_; }
  double Number(const std::string& key, double fallback, double lo, double hi) {
    used_.push_back(key);
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (*end != '\0' || !(v >= lo && v <= hi)) {
      Fail("--" + key + " expects a number in [" + Format(lo) + ", " + Format(hi) + "], got '" +
           it->second + "'");
    }
    return v;
  }
  std::string String(const std::string& key, const std::string& fallback) {
    used_.push_back(key);
    auto it = values_.find(key);
    return it == values_.end() ? fallback : it->second;
  }
  // After every option was asked for: any left is unknown.
  void CheckAllUsed() const {
    for (const auto& [key, value] : values_) {
      if (std::find(used_.begin(), used_.end(), key) == used_.end())
        Fail("unknown option '--" + key + "'");
    }
  }
  [[noreturn]] void Fail(const std::string& message) const {
    std::fprintf(stderr, "cfswarm %s: %s\nTry 'cfswarm %s --help'.\n", program_, message.c_str(),
                 program_);
    std::exit(2);
  }

 private:
  static std::string Format(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
  const char* program_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> used_;
  bool help_ = false;
};

}  // namespace cfswarm::dds
