// Reads parameter structs from YAML through their schema (vehicles/param_schema.h): nested maps
// become dotted keys; unknown keys, wrong types and out-of-range values are errors that name
// the file, the line and the key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "io/input_error.h"
#include "vehicles/param_schema.h"

namespace cfswarm {

// A YAML file, parsed; syntax errors become InputError with the file and line.
YAML::Node LoadYamlFile(const std::string& path);

std::string FormatNumber(double value);

// The parsed number, or InputError naming the key.
double ReadNumber(const std::string& file, const YAML::Node& node, const std::string& key);

template <class T>
void ApplyYaml(const std::string& file, const YAML::Node& map, const ParamSchema<T>& schema,
               T* params, const std::string& prefix = "", const char* skip_key = nullptr) {
  if (!map.IsMap()) FailAt(file, map, prefix.empty() ? "(top level)" : prefix, "expected a map");
  for (const auto& item : map) {
    const std::string name = item.first.as<std::string>();
    if (skip_key && prefix.empty() && name == skip_key) continue;
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const ParamField<T>* field = nullptr;
    bool is_group = false;
    for (const auto& f : schema) {
      const std::string fk = f.key;
      if (fk == key) field = &f;
      if (fk.size() > key.size() && fk.compare(0, key.size() + 1, key + ".") == 0) is_group = true;
    }
    const YAML::Node& value = item.second;
    if (!field && is_group) {
      ApplyYaml(file, value, schema, params, key);
      continue;
    }
    if (!field) FailAt(file, item.first, key, "unknown key");
    double values[3] = {0, 0, 0};
    if (field->count == 1) {
      if (!value.IsScalar()) FailAt(file, value, key, "expected a single value");
      if (std::string(field->unit) == "bool") {
        bool b = false;
        if (!YAML::convert<bool>::decode(value, b))
          FailAt(file, value, key, "expected true or false");
        values[0] = b ? 1.0 : 0.0;
      } else {
        values[0] = ReadNumber(file, value, key);
      }
    } else {
      if (!value.IsSequence() || static_cast<int>(value.size()) != field->count) {
        FailAt(file, value, key, "expected a list of " + std::to_string(field->count) + " numbers");
      }
      for (int i = 0; i < field->count; ++i) values[i] = ReadNumber(file, value[i], key);
    }
    for (int i = 0; i < field->count; ++i) {
      if (!(values[i] >= field->min && values[i] <= field->max)) {
        FailAt(file, value, key,
               "value " + value.as<std::string>("?") + " is outside [" + FormatNumber(field->min) +
                   ", " + FormatNumber(field->max) + "] " + field->unit);
      }
      if (field->integer && values[i] != std::round(values[i])) {
        FailAt(file, value, key, "expected a whole number");
      }
    }
    field->set(*params, values);
  }
}

// Throws InputError listing the required keys still unset.
template <class T>
void RequireComplete(const std::string& file, const ParamSchema<T>& schema, const T& params) {
  const auto missing = MissingKeys(schema, params);
  if (missing.empty()) return;
  std::string list;
  for (const auto& key : missing) list += (list.empty() ? "" : ", ") + key;
  FailFile(file, "missing key(s): " + list);
}

}  // namespace cfswarm
