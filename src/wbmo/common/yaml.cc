#include "wbmo/common/yaml.h"

#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace wbmo {
namespace {

template <typename T>
const char* TypeName() {
  if constexpr (std::is_same_v<T, double>) return "a number";
  if constexpr (std::is_same_v<T, int>) return "an integer";
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  if constexpr (std::is_same_v<T, std::string>) return "a string";
  return "a value";
}

template <typename T>
bool Convert(const YAML::Node& n, T* out) {
  if (!n.IsScalar()) return false;
  try {
    *out = n.as<T>();
  } catch (const YAML::Exception&) {
    return false;
  }
  if constexpr (std::is_same_v<T, double>) {
    if (!std::isfinite(*out)) return false;
  }
  return true;
}

int LineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

const char* KindOf(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsScalar()) return "a scalar";
  if (n.IsNull()) return "nothing";
  return "a mapping";
}

// Rejects a mapping that holds the same key twice (yaml-cpp keeps both and node[key] returns the
// first, so the second would be ignored silently). Iterative: nesting depth is bounded only by
// yaml-cpp's parser limit.
void RejectDuplicateKeys(const YAML::Node& root, const std::string& name) {
  std::vector<std::pair<YAML::Node, std::string>> todo{{root, ""}};
  while (!todo.empty()) {
    const auto [node, path] = todo.back();
    todo.pop_back();
    auto join = [&p = path](const std::string& key) { return p.empty() ? key : p + "." + key; };
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i)
        todo.emplace_back(node[i], path + "[" + std::to_string(i) + "]");
    } else if (node.IsMap()) {
      std::map<std::string, int> first_line;
      for (const auto& kv : node) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "<complex key>";
        const int line = LineOf(kv.first);
        const auto [it, inserted] = first_line.emplace(key, line);
        if (!inserted && kv.first.IsScalar())
          wbmo::Fail({name, line, join(key)}, "duplicate key (first at line {})", it->second);
        todo.emplace_back(kv.second, join(key));
      }
    }
  }
}

YAML::Node Parse(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    wbmo::Fail({name, e.mark.line + 1, ""},
               "YAML nested deeper than {} levels (the parser's limit); a config needs a few",
               e.depth());
  } catch (const YAML::Exception& e) {
    wbmo::Fail({name, e.mark.line + 1, ""}, "YAML syntax error: {}", e.msg);
  }
  if (!root.IsMap()) {
    if (root.IsNull() && text.find_first_not_of(" \t\r\n") == std::string::npos)
      wbmo::Fail({name, 1, ""}, "empty file: expected a YAML mapping at the top level");
    wbmo::Fail({name, std::max(1, LineOf(root)), ""},
               "expected a YAML mapping at the top level, got {}", KindOf(root));
  }
  RejectDuplicateKeys(root, name);
  return root;
}

}  // namespace

YamlMap YamlMap::LoadFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    wbmo::Fail({file.string(), 0, ""}, "is a directory, expected a YAML file");
  std::ifstream in(file);
  if (!in) wbmo::Fail({file.string(), 0, ""}, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return YamlMap(Parse(ss.str(), file.string()), file, "");
}

YamlMap YamlMap::LoadString(const std::string& text, const std::string& name) {
  return YamlMap(Parse(text, name), name, "");
}

YamlMap::YamlMap(YAML::Node node, std::filesystem::path file, std::string path)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()) {}

bool YamlMap::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

std::vector<std::string> YamlMap::Keys() const {
  std::vector<std::string> keys;
  for (const auto& kv : node_) {
    // A key must be a plain scalar (`[arm, trunk]: hands` is a list used as a key).
    if (!kv.first.IsScalar())
      wbmo::Fail({file_.string(), LineOf(kv.first), path_},
                 "a key must be a plain name, not a list or a mapping");
    keys.push_back(kv.first.as<std::string>());
  }
  return keys;
}

std::string YamlMap::KeyPath(const std::string& key) const {
  if (path_.empty()) return key;
  if (key.empty()) return path_;
  return path_ + "." + key;
}

ErrorContext YamlMap::Where(const std::string& key) const {
  int line = 0;
  YAML::Node n = key.empty() ? node_ : node_[key];
  if (n && n.Mark().line >= 0) line = n.Mark().line + 1;
  if (!n && node_.Mark().line >= 0) line = node_.Mark().line + 1;
  return {file_.string(), line, KeyPath(key)};
}

void YamlMap::Fail(const std::string& key, const std::string& what) const {
  throw Error(Where(key), what);
}

YAML::Node YamlMap::Require(const std::string& key) const {
  used_->insert(key);
  YAML::Node n = node_[key];
  if (!n) Fail(key, "required key is missing");
  return n;
}

template <typename T>
T YamlMap::Get(const std::string& key) const {
  YAML::Node n = Require(key);
  T value{};
  if (!Convert(n, &value)) Fail(key, std::string("expected ") + TypeName<T>());
  return value;
}

template <typename T>
T YamlMap::Get(const std::string& key, const T& fallback) const {
  used_->insert(key);
  if (!node_[key]) return fallback;
  return Get<T>(key);
}

double YamlMap::GetInRange(const std::string& key, double lo, double hi) const {
  const double v = Get<double>(key);
  if (v < lo || v > hi) Fail(key, fmt::format("value {} is outside [{}, {}]", v, lo, hi));
  return v;
}

template <typename T>
std::vector<T> YamlMap::GetList(const std::string& key, std::size_t size) const {
  YAML::Node n = Require(key);
  if (!n.IsSequence()) Fail(key, std::string("expected a list of ") + TypeName<T>() + "s");
  if (size > 0 && n.size() != size)
    Fail(key, fmt::format("expected {} values, got {}", size, n.size()));
  std::vector<T> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    T value{};
    if (!Convert(n[i], &value)) Fail(key, fmt::format("item {}: expected {}", i, TypeName<T>()));
    out.push_back(value);
  }
  return out;
}

YamlMap YamlMap::Map(const std::string& key) const {
  YAML::Node n = Require(key);
  if (!n.IsMap()) Fail(key, "expected a mapping");
  return YamlMap(n, file_, KeyPath(key));
}

std::vector<YamlMap> YamlMap::MapList(const std::string& key) const {
  YAML::Node n = Require(key);
  if (!n.IsSequence()) Fail(key, "expected a list");
  std::vector<YamlMap> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item = KeyPath(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      const int line = n[i].Mark().line >= 0 ? n[i].Mark().line + 1 : 0;
      throw Error({file_.string(), line, item}, "expected a mapping");
    }
    out.emplace_back(n[i], file_, item);
  }
  return out;
}

YAML::Node YamlMap::Node(const std::string& key) const { return Require(key); }

std::filesystem::path YamlMap::GetPath(const std::string& key) const {
  std::filesystem::path p = Get<std::string>(key);
  if (p.is_relative()) p = file_.parent_path() / p;
  return p.lexically_normal();
}

std::filesystem::path YamlMap::GetInputPath(const std::string& key, PathKind kind) const {
  const std::filesystem::path p = GetPath(key);
  std::error_code ec;
  const auto status = std::filesystem::status(p, ec);
  if (!std::filesystem::exists(status)) Fail(key, fmt::format("'{}' does not exist", p.string()));
  const bool dir = std::filesystem::is_directory(status);
  if (kind == PathKind::kFile && dir)
    Fail(key, fmt::format("'{}' is a directory, expected a file", p.string()));
  if (kind == PathKind::kDirectory && !dir)
    Fail(key, fmt::format("'{}' is not a directory", p.string()));
  return p;
}

YamlMap YamlMap::LoadReferenced(const std::string& key) const {
  const std::filesystem::path p = GetPath(key);
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec))
    Fail(key, fmt::format("'{}' is a directory, expected a YAML file", p.string()));
  if (!std::ifstream(p)) Fail(key, fmt::format("cannot open '{}'", p.string()));
  return LoadFile(p);
}

void YamlMap::Finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!used_->count(key)) Fail(key, "unknown key");
  }
}

template double YamlMap::Get<double>(const std::string&) const;
template int YamlMap::Get<int>(const std::string&) const;
template bool YamlMap::Get<bool>(const std::string&) const;
template std::string YamlMap::Get<std::string>(const std::string&) const;
template double YamlMap::Get<double>(const std::string&, const double&) const;
template int YamlMap::Get<int>(const std::string&, const int&) const;
template bool YamlMap::Get<bool>(const std::string&, const bool&) const;
template std::string YamlMap::Get<std::string>(const std::string&, const std::string&) const;
template std::vector<double> YamlMap::GetList<double>(const std::string&, std::size_t) const;
template std::vector<int> YamlMap::GetList<int>(const std::string&, std::size_t) const;
template std::vector<std::string> YamlMap::GetList<std::string>(const std::string&,
                                                                std::size_t) const;

}  // namespace wbmo
