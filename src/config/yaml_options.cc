#include "mmvo/config/yaml_options.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "mmvo/core/error.h"
#include "mmvo/core/file_paths.h"

namespace mmvo {

namespace {

// Reads fields from a YAML map, records which keys were used and rejects the others.
class YamlReader final : public OptionVisitor {
 public:
  YamlReader(const YAML::Node& node, std::string source, std::string prefix)
      : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {}

  void Field(const char* key, int* value, const char* doc, Range range) override {
    const YAML::Node n = Take(key);
    if (!n) return;
    const double x = ReadNumber(n, key);
    if (x != std::floor(x) || std::abs(x) > 2e9) Fail(key, "must be an integer, got '" + n.Scalar() + "'");
    CheckRange(key, x, range);
    *value = static_cast<int>(x);
  }
  void Field(const char* key, double* value, const char* doc, Range range) override {
    const YAML::Node n = Take(key);
    if (!n) return;
    const double x = ReadNumber(n, key);
    CheckRange(key, x, range);
    *value = x;
  }
  void Field(const char* key, bool* value, const char* doc) override {
    const YAML::Node n = Take(key);
    if (!n) return;
    const std::string s = ScalarOf(n, key);
    if (s == "true" || s == "True" || s == "yes" || s == "on") {
      *value = true;
    } else if (s == "false" || s == "False" || s == "no" || s == "off") {
      *value = false;
    } else {
      Fail(key, "must be true or false, got '" + s + "'");
    }
  }
  void Field(const char* key, std::string* value, const char* doc, const std::vector<std::string>& choices) override {
    const YAML::Node n = Take(key);
    if (!n) return;
    const std::string s = ScalarOf(n, key);
    if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
      Fail(key, "unknown value '" + s + "'; valid values: " + JoinNames(choices));
    }
    *value = s;
  }
  void Field(const char* key, std::vector<std::string>* value, const char* doc) override {
    const YAML::Node n = Take(key);
    if (!n) return;
    if (!n.IsSequence()) Fail(key, "must be a list, e.g. [a, b]");
    std::vector<std::string> out;
    for (const auto& item : n) {
      if (!item.IsScalar()) Fail(key, "list items must be plain values");
      out.push_back(item.Scalar());
    }
    *value = out;
  }
  void Section(const char* key, const std::function<void(OptionVisitor&)>& body) override {
    const YAML::Node n = Take(key);
    if (!n || n.IsNull()) return;
    if (!n.IsMap()) Fail(key, "must be a map of options");
    YamlReader sub(n, source_, OptionKeyPath(prefix_, key));
    body(sub);
    sub.RejectUnknown();
  }

  void RejectUnknown() const {
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) {  // `? [a, b]: 1` or `{x: 1}: 2`: YAML allows it, options never
        throw ConfigError(source_ + ":" + std::to_string(kv.first.Mark().line + 1) + ": " +
                          (prefix_.empty() ? std::string() : prefix_ + ": ") +
                          "a key must be a plain name, not a list or a map");
      }
      const std::string k = kv.first.Scalar();
      if (!used_.count(k)) {
        throw ConfigError(source_ + ": unknown key '" + OptionKeyPath(prefix_, k.c_str()) + "'" +
                          (known_.empty() ? "" : " (known here: " + JoinNames(known_) + ")"));
      }
    }
  }

 private:
  YAML::Node Take(const char* key) {
    known_.push_back(key);
    used_.insert(key);
    const YAML::Node n = node_[key];
    return n;
  }
  [[noreturn]] void Fail(const char* key, const std::string& what) const {
    throw ConfigError(source_ + ": " + OptionKeyPath(prefix_, key) + ": " + what);
  }
  std::string ScalarOf(const YAML::Node& n, const char* key) const {
    if (!n.IsScalar()) Fail(key, "must be a single value");
    return n.Scalar();
  }
  double ReadNumber(const YAML::Node& n, const char* key) const {
    const std::string s = ScalarOf(n, key);
    std::istringstream is(s);
    double x = 0.0;
    is >> x;
    if (is.fail() || !is.eof() || !std::isfinite(x)) Fail(key, "must be a number, got '" + s + "'");
    return x;
  }
  void CheckRange(const char* key, double x, const Range& range) const {
    if (!range.Contains(x)) {
      std::ostringstream os;
      os << "must be " << range.Describe() << ", got " << x;
      Fail(key, os.str());
    }
  }

  YAML::Node node_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> used_;
  std::vector<std::string> known_;
};

class YamlDumper final : public OptionVisitor {
 public:
  explicit YamlDumper(YAML::Emitter* out) : out_(out) {}
  void Field(const char* key, int* value, const char*, Range) override {
    *out_ << YAML::Key << key << YAML::Value << *value;
  }
  void Field(const char* key, double* value, const char*, Range) override {
    // Shortest text that reads back to the same double (0.3, not 0.29999999999999999).
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof(buf), *value);
    *out_ << YAML::Key << key << YAML::Value << std::string(buf, res.ptr);
  }
  void Field(const char* key, bool* value, const char*) override { *out_ << YAML::Key << key << YAML::Value << *value; }
  void Field(const char* key, std::string* value, const char*, const std::vector<std::string>&) override {
    *out_ << YAML::Key << key << YAML::Value << *value;
  }
  void Field(const char* key, std::vector<std::string>* value, const char*) override {
    *out_ << YAML::Key << key << YAML::Value << YAML::Flow << *value;
  }
  void Section(const char* key, const std::function<void(OptionVisitor&)>& body) override {
    *out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    body(*this);
    *out_ << YAML::EndMap;
  }

 private:
  YAML::Emitter* out_;
};

// yaml-cpp keeps both entries of a repeated key and node[key] finds the first: a second `tracker:`
// section would be ignored in silence. Every map of the document is checked, at any depth.
void RejectDuplicateKeys(const YAML::Node& node, const std::string& source, const std::string& prefix) {
  if (node.IsSequence()) {
    for (const auto& item : node) RejectDuplicateKeys(item, source, prefix);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) continue;  // RejectUnknown names that
    const std::string key = kv.first.Scalar();
    const int line = kv.first.Mark().line + 1;
    const auto [it, inserted] = first_line.emplace(key, line);
    if (!inserted) {
      throw ConfigError(source + ":" + std::to_string(line) + ": duplicate key '" + OptionKeyPath(prefix, key.c_str()) +
                        "' (first at line " + std::to_string(it->second) + ")");
    }
    RejectDuplicateKeys(kv.second, source, OptionKeyPath(prefix, key.c_str()));
  }
}

}  // namespace

void ApplyYamlText(const std::string& yaml_text, const std::string& source, const VisitFn& visit,
                   const std::string& root_key) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(source + ": the document must be a YAML map of options");
  RejectDuplicateKeys(root, source, "");
  if (!root_key.empty()) {
    const YAML::Node sub = root[root_key];
    if (!sub) throw ConfigError(source + ": missing top-level key '" + root_key + "'");
    if (!sub.IsMap()) throw ConfigError(source + ": " + root_key + ": must be a map of options");
    YamlReader reader(sub, source, root_key);
    visit(reader);
    reader.RejectUnknown();
    return;
  }
  YamlReader reader(root, source, "");
  visit(reader);
  reader.RejectUnknown();
}

void ApplyYamlFile(const std::string& path, const VisitFn& visit, const std::string& root_key) {
  ApplyYamlText(ReadYamlFile(path), path, visit, root_key);
}

std::string ReadYamlFile(const std::string& path) {
  const std::string kind = NotARegularFile(path);
  if (!kind.empty()) throw IoError(path, 0, "configuration file " + kind);
  std::ifstream in(path);
  if (!in) throw IoError(path, 0, "cannot open configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string DumpYaml(const VisitFn& visit) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  YamlDumper dumper(&out);
  visit(dumper);
  out << YAML::EndMap;
  return out.c_str();
}

}  // namespace mmvo
