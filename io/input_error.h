// Bad input: a file, a line and a key, and what is wrong. Every loader throws this, and the
// command line turns it into a message and a non-zero exit status.
#pragma once

#include <stdexcept>
#include <string>

namespace YAML {
class Node;
}

namespace cfswarm {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "file:line: key 'k': message" (line from the YAML node; omitted when unknown).
[[noreturn]] void FailAt(const std::string& file, const YAML::Node& node, const std::string& key,
                         const std::string& message);
[[noreturn]] void FailFile(const std::string& file, const std::string& message);

}  // namespace cfswarm
