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

bool FindParamFile(const std::string& name_or_path, const std::string& shipped_dir,
                   const std::string& from_file, std::string* path) {
  const bool shipped =
      name_or_path.find('/') == std::string::npos && fs::path(name_or_path).extension() != ".yaml";
  fs::path p;
  if (shipped) {
    p = fs::path(DataDir()) / shipped_dir / (name_or_path + ".yaml");
  } else {
    p = name_or_path;
    if (p.is_relative() && !from_file.empty()) p = fs::path(from_file).parent_path() / p;
  }
  *path = p.lexically_normal().string();
  return fs::exists(p);
}

std::string ResolveParamFile(const std::string& name_or_path, const std::string& shipped_dir,
                             const std::string& from_file) {
  std::string path;
  if (!FindParamFile(name_or_path, shipped_dir, from_file, &path)) {
    throw InputError((from_file.empty() ? std::string("cfswarm") : from_file) + ": no file '" +
                     name_or_path + "' (looked for " + path + ")");
  }
  return path;
}

Crazyflie2Params LoadProfile(const std::string& name_or_path, const std::string& from_file) {
  return LoadParamFile(name_or_path, from_file, Crazyflie2Schema(), "vehicles/profiles");
}

CrazySGains LoadCrazySGains(const std::string& name_or_path, const std::string& from_file) {
  return LoadParamFile(name_or_path, from_file, CrazySGainsSchema(), "vehicles/controllers");
}

PidGains LoadPidGains(const std::string& name_or_path, const std::string& from_file) {
  return LoadParamFile(name_or_path, from_file, PidGainsSchema(), "vehicles/controllers");
}

MellingerGains LoadMellingerGains(const std::string& name_or_path, const std::string& from_file) {
  return LoadParamFile(name_or_path, from_file, MellingerGainsSchema(), "vehicles/controllers");
}

ComplementaryFilterParams LoadFilterParams(const std::string& name_or_path,
                                           const std::string& from_file) {
  return LoadParamFile(name_or_path, from_file, ComplementaryFilterSchema(), "vehicles/estimators");
}

}  // namespace cfswarm
