// Reads parameter structs from YAML through their schema (vehicles/param_schema.h): nested maps
// become dotted keys; unknown keys, wrong types and out-of-range values are errors that name
// the file, the line and the key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>

#include "io/input_error.h"
#include "vehicles/param_schema.h"

namespace cfswarm {

// A YAML file, parsed; syntax errors become InputError with the file and line. A file holds one
// document, and no map gives a key twice (both refused with the line).
YAML::Node LoadYamlFile(const std::string& path);

// How many files LoadYamlFile has read and parsed in this process (not the trees a cache
// returned): tests count a scenario's reads with it.
long YamlFilesParsed();

// While one of these lives (on this thread), LoadYamlFile parses each path once and returns the
// same tree after: a scenario of 20,000 vehicles naming one profile reads that profile once.
class YamlFileCache {
 public:
  YamlFileCache();
  ~YamlFileCache();
  YamlFileCache(const YamlFileCache&) = delete;
  YamlFileCache& operator=(const YamlFileCache&) = delete;

 private:
  friend YAML::Node LoadYamlFile(const std::string& path);
  std::map<std::string, YAML::Node> files_;
  YamlFileCache* outer_;
};

std::string FormatNumber(double value);

// The parsed number, or InputError naming the key.
double ReadNumber(const std::string& file, const YAML::Node& node, const std::string& key);

// The name of a map's key `node` in the map at `where`, or InputError naming the file and line:
// a key must be a plain name, not a list or map (YAML's complex key "? [a]") nor a tagged or
// empty value ("!tag:"), which yaml-cpp cannot turn into a string.
std::string KeyName(const std::string& file, const YAML::Node& node, const std::string& where);

// Reads `map` into `params` through `fields` (nested maps are dotted keys below `prefix`);
// `skip_key` at the top level is left to the caller (a profile's `base`).
void ApplyYaml(const std::string& file, const YAML::Node& map, const ParamFields& fields,
               void* params, const std::string& prefix = "", const char* skip_key = nullptr);
template <class T>
void ApplyYaml(const std::string& file, const YAML::Node& map, const ParamSchema<T>& schema,
               T* params, const std::string& prefix = "", const char* skip_key = nullptr) {
  ApplyYaml(file, map, static_cast<const ParamFields&>(schema), static_cast<void*>(params), prefix,
            skip_key);
}

// Throws InputError listing the required keys still unset.
void RequireComplete(const std::string& file, const ParamFields& fields, const void* params);
template <class T>
void RequireComplete(const std::string& file, const ParamSchema<T>& schema, const T& params) {
  RequireComplete(file, static_cast<const ParamFields&>(schema), static_cast<const void*>(&params));
}

}  // namespace cfswarm
