#include "io/yaml_params.h"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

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

namespace {

// yaml-cpp keeps both entries of a repeated key and a lookup finds the first: `duration: 1` then
// `duration: 7` would run 1 s. Every map of the file is checked once, here, for all readers.
// Aliases (`*name`) share nodes, so a small file can expand to an exponential tree ("a billion
// laughs"); the walk stops at kMaxNodes visits with a clear error instead of running for ever.
constexpr long kMaxNodes = 4'000'000;

// Where a node is, as a chain to the root; spelled out ("vehicles[0].id") only for a message.
struct NodePath {
  const NodePath* parent = nullptr;
  const std::string* key = nullptr;  // a map entry's key, or
  std::size_t index = 0;             // a sequence element's index
  std::string Dotted() const {
    if (!parent) return "";
    const std::string up = parent->Dotted();
    if (!key) return up + "[" + std::to_string(index) + "]";
    return up.empty() ? *key : up + "." + *key;
  }
};

void RefuseDuplicateKeys(const std::string& path, const YAML::Node& node, const NodePath& at,
                         long* visits) {
  if (++*visits > kMaxNodes) {
    FailFile(path, "more than " + std::to_string(kMaxNodes) +
                       " YAML nodes once its aliases are expanded; refusing to read it");
  }
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      RefuseDuplicateKeys(path, node[i], NodePath{&at, nullptr, i}, visits);
  } else if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& item : node) {
      // Complex and tagged keys are refused by KeyName where the map is read.
      if (!item.first.IsScalar()) continue;
      const NodePath here{&at, &item.first.Scalar(), 0};
      if (!seen.insert(item.first.Scalar()).second) {
        FailAt(path, item.first, here.Dotted(),
               "given twice in one map (only the first would be used, silently)");
      }
      RefuseDuplicateKeys(path, item.second, here, visits);
    }
  }
}

// Sees where each YAML document of a file starts and where its first node other than a null is.
class DocumentEvents : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    start = mark;
    content = false;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Content(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    Content(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    Content(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Content(mark);
  }
  void OnMapEnd() override {}

  YAML::Mark start;  // where the document starts
  bool content = false;
  YAML::Mark first;  // its first node, once content

 private:
  void Content(const YAML::Mark& mark) {
    if (!content) first = mark;
    content = true;
  }
};

// Refuses a second document: every reader would ignore it. This replaces yaml-cpp's LoadAll,
// which (in Debian 12's 0.7) never returns on some malformed inputs (a stray ',' after an
// indented map, "  a: b\n ,"): its parser then yields an empty document for ever without moving
// on, each one kept in memory. Here a document that starts where the one before it started is
// such a stall, refused at its line; otherwise every document moves forward, so the loop ends.
void CheckDocuments(const std::string& path, const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentEvents events;
  YAML::Mark previous = YAML::Mark::null_mark();
  for (int k = 0; parser.HandleNextDocument(events); ++k) {
    if (k > 0 && events.content) {
      FailFile(path + ":" + std::to_string(events.first.line + 1),
               "key '(top level)': a second YAML document ('---'); a file holds one "
               "scenario, world or parameter set");
    }
    if (k > 0 && events.start.pos == previous.pos) {
      FailFile(path + ":" + std::to_string(events.start.line + 1),
               "key '(top level)': not valid YAML here (the parser cannot go on past it)");
    }
    previous = events.start;
  }
}

}  // namespace

namespace {
thread_local YamlFileCache* active_cache = nullptr;
std::atomic<long> files_parsed{0};
}  // namespace

long YamlFilesParsed() { return files_parsed.load(); }

YamlFileCache::YamlFileCache() : outer_(active_cache) { active_cache = this; }
YamlFileCache::~YamlFileCache() { active_cache = outer_; }

YAML::Node LoadYamlFile(const std::string& path) {
  if (active_cache) {
    const auto found = active_cache->files_.find(path);
    if (found != active_cache->files_.end()) return found->second;
  }
  // A folder opens like a file but fails on the first read, with only libstdc++'s words.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) FailFile(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) FailFile(path, "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  YAML::Node document;
  ++files_parsed;
  try {
    CheckDocuments(path, text.str());
    document = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  long visits = 0;
  RefuseDuplicateKeys(path, document, NodePath{}, &visits);
  if (active_cache) active_cache->files_.emplace(path, document);
  return document;
}

std::string KeyName(const std::string& file, const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar() || (node.Tag() != "?" && node.Tag() != "!" && !node.Tag().empty())) {
    FailAt(file, node, where.empty() ? "(top level)" : where,
           "expected a plain key (a name), not a list, a map or a tagged value");
  }
  return node.Scalar();
}

double ReadNumber(const std::string& file, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) FailAt(file, node, key, "expected a number");
  double value = 0;
  if (!YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    FailAt(file, node, key, "expected a finite number, got '" + node.Scalar() + "'");
  }
  return value;
}

void ApplyYaml(const std::string& file, const YAML::Node& map, const ParamFields& fields,
               void* params, const std::string& prefix, const char* skip_key) {
  if (!map.IsMap()) FailAt(file, map, prefix.empty() ? "(top level)" : prefix, "expected a map");
  for (const auto& item : map) {
    const std::string name = KeyName(file, item.first, prefix);
    if (skip_key && prefix.empty() && name == skip_key) continue;
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const ParamField* field = nullptr;
    bool is_group = false;
    for (const auto& f : fields) {
      const std::string fk = f.key;
      if (fk == key) field = &f;
      if (fk.size() > key.size() && fk.compare(0, key.size() + 1, key + ".") == 0) is_group = true;
    }
    const YAML::Node& value = item.second;
    if (!field && is_group) {
      ApplyYaml(file, value, fields, params, key);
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
    field->set(params, values);
  }
}

void RequireComplete(const std::string& file, const ParamFields& fields, const void* params) {
  const auto missing = MissingKeys(fields, params);
  if (missing.empty()) return;
  std::string list;
  for (const auto& key : missing) list += (list.empty() ? "" : ", ") + key;
  FailFile(file, "missing key(s): " + list);
}

}  // namespace cfswarm
