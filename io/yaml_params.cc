#include "io/yaml_params.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace cfswarm {

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void FailAt(const std::string& file, const YAML::Node& node, const std::string& key,
            const std::string& message) {
  std::string where = file;
  const YAML::Mark mark = node.Mark();
  if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1);
  throw InputError(where + ": key '" + key + "': " + message);
}

void FailFile(const std::string& file, const std::string& message) {
  throw InputError(file + ": " + message);
}

YAML::Node LoadYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) FailFile(path, "cannot open the file");
  try {
    return YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

double ReadNumber(const std::string& file, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) FailAt(file, node, key, "expected a number");
  double value = 0;
  if (!YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    FailAt(file, node, key, "expected a finite number, got '" + node.Scalar() + "'");
  }
  return value;
}

}  // namespace cfswarm
