// Strict YAML access for config files (robot.yaml, lift_box.yaml, ...).
//
// YamlMap wraps one YAML mapping and remembers which keys were read, so
// Finish() can reject unknown keys. Every error names the file, the line
// (from yaml-cpp's marks, 1-based) and the full key path, e.g.
//   models/icub/robot.yaml:12: frames.left_hand: expected a string
#pragma once

#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "wbmo/common/error.h"

namespace wbmo {

class YamlMap {
 public:
  // Loads a file whose root is a mapping; syntax errors name file and line.
  static YamlMap LoadFile(const std::filesystem::path& file);
  // Parses YAML text (for tests and embedded configs); `name` stands in for the file.
  static YamlMap LoadString(const std::string& text, const std::string& name);

  YamlMap(YAML::Node node, std::filesystem::path file, std::string path);

  bool Has(const std::string& key) const;
  // Keys in file order.
  std::vector<std::string> Keys() const;

  // Required scalar of type T (double, int, bool, std::string).
  template <typename T>
  T Get(const std::string& key) const;
  // Optional scalar: `fallback` when the key is absent.
  template <typename T>
  T Get(const std::string& key, const T& fallback) const;
  // Required number in [lo, hi].
  double GetInRange(const std::string& key, double lo, double hi) const;
  // Required list of scalars; `size` > 0 demands that many.
  template <typename T>
  std::vector<T> GetList(const std::string& key, std::size_t size = 0) const;

  // Required nested mapping / list of mappings.
  YamlMap Map(const std::string& key) const;
  std::vector<YamlMap> MapList(const std::string& key) const;
  // The raw node of a key (marks it used).
  YAML::Node Node(const std::string& key) const;

  // A path value resolved against the directory of this file.
  std::filesystem::path GetPath(const std::string& key) const;
  // A path value (resolved like GetPath) that must exist as a file, a directory or either;
  // else the error names this key: "cfg.yaml:4: demonstrations.manifest: '/x' is a directory,
  // expected a file". For config loaders whose references are read later (robot, manifest).
  enum class PathKind { kFile, kDirectory, kFileOrDirectory };
  std::filesystem::path GetInputPath(const std::string& key, PathKind kind) const;
  // Loads the YAML file a path value names (e.g. `base`, `manifest`). A missing, unreadable or
  // directory path is reported at this key: "cfg.yaml:3: base: '...' is a directory, ...".
  YamlMap LoadReferenced(const std::string& key) const;

  // Throws for every key present but never read.
  void Finish() const;

  // Context for an error about `key` (empty = this mapping itself).
  ErrorContext Where(const std::string& key = "") const;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

  const std::filesystem::path& file() const { return file_; }
  const std::string& path() const { return path_; }
  // The mapping itself (e.g. to fingerprint what was read); reading it marks nothing used.
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node Require(const std::string& key) const;
  std::string KeyPath(const std::string& key) const;

  YAML::Node node_;
  std::filesystem::path file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace wbmo
