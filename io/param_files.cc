#include "io/param_files.h"

#include <cstdlib>
#include <filesystem>

#include "io/yaml_params.h"
#include "vehicles/params_schema.h"

namespace cfswarm {
namespace {

namespace fs = std::filesystem;

template <class T>
T LoadWithBase(const std::string& path, const ParamSchema<T>& schema, const char* shipped_dir,
               int depth) {
  if (depth > 8) FailFile(path, "'base' profiles nest too deep (a cycle?)");
  const YAML::Node root = LoadYamlFile(path);
  if (!root.IsMap()) FailFile(path, "expected a map of parameters");
  T params;
  if (const YAML::Node base = root["base"]) {
    if (!base.IsScalar()) FailAt(path, base, "base", "expected a profile name or path");
    params = LoadWithBase(ResolveParamFile(base.Scalar(), shipped_dir, path), schema, shipped_dir,
                          depth + 1);
  } else {
    ApplyDefaults(schema, &params);
  }
  ApplyYaml(path, root, schema, &params, "", "base");
  return params;
}

template <class T>
T LoadParamFile(const std::string& name_or_path, const std::string& from_file,
                const ParamSchema<T>& schema, const char* shipped_dir) {
  const std::string path = ResolveParamFile(name_or_path, shipped_dir, from_file);
  T params = LoadWithBase(path, schema, shipped_dir, 0);
  RequireComplete(path, schema, params);
  return params;
}

}  // namespace

std::string DataDir() {
  if (const char* dir = std::getenv("CFSWARM_DATA_DIR"); dir && *dir) return dir;
  return CFSWARM_SOURCE_DIR;
}

std::string ResolveParamFile(const std::string& name_or_path, const std::string& shipped_dir,
                             const std::string& from_file) {
  const bool shipped =
      name_or_path.find('/') == std::string::npos && fs::path(name_or_path).extension() != ".yaml";
  fs::path path;
  if (shipped) {
    path = fs::path(DataDir()) / shipped_dir / (name_or_path + ".yaml");
  } else {
    path = name_or_path;
    if (path.is_relative() && !from_file.empty()) path = fs::path(from_file).parent_path() / path;
  }
  if (!fs::exists(path)) {
    const std::string what =
        shipped ? "no shipped file '" + name_or_path + "' (looked for " + path.string() + ")"
                : "file not found: " + path.string();
    throw InputError((from_file.empty() ? std::string("cfswarm") : from_file) + ": " + what);
  }
  return path.lexically_normal().string();
}

Crazyflie2Params LoadProfile(const std::string& name_or_path, const std::string& from_file) {
  return LoadParamFile(name_or_path, from_file, Crazyflie2Schema(), "vehicles/profiles");
}

CrazySGains LoadCrazySGains(const std::string& name_or_path, const std::string& from_file) {
  return LoadParamFile(name_or_path, from_file, CrazySGainsSchema(), "vehicles/controllers");
}

ComplementaryFilterParams LoadFilterParams(const std::string& name_or_path,
                                           const std::string& from_file) {
  return LoadParamFile(name_or_path, from_file, ComplementaryFilterSchema(), "vehicles/estimators");
}

}  // namespace cfswarm
