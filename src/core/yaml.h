#pragma once
/// \file Strict YAML reading: every error names the file, the line and the field.
///
/// Config structs with defaults are filled from YAML maps 1:1 (`YamlMap m(node, file); m.get("rate_hz",
/// cfg.rate_hz, 0.0, 1e6); m.finish();`): an unknown key, a wrong type or a value out of range throws
/// InputError at the line of the offending value.
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "core/error.h"

namespace fuselab {

/// Loads a YAML file; syntax errors become InputError(file, line, ...).
YAML::Node load_yaml_file(const std::string& path);
/// Parses YAML text (the `file` name is used for messages).
YAML::Node load_yaml_string(const std::string& text, const std::string& file);

/// 1-based line of a node (0 when unknown).
inline int yaml_line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

class YamlMap {
 public:
  /// \param node  must be a map (or null/absent: then every get() keeps its default)
  /// \param where the field path for messages ("laser", "behaviors[1]")
  YamlMap(const YAML::Node& node, std::string file, std::string where = "");

  bool has(const std::string& key) const;
  /// The raw child node (marks the key as known).
  YAML::Node node(const std::string& key);
  void get(const std::string& key, double& out, double lo = -1e300, double hi = 1e300);
  void get(const std::string& key, int& out, int lo = -2147483647, int hi = 2147483647);
  void get(const std::string& key, unsigned long long& out);
  void get(const std::string& key, bool& out);
  void get(const std::string& key, std::string& out);
  void get(const std::string& key, std::vector<double>& out);
  /// Degrees in the file, radians in `out_rad` (key names end in _deg).
  void get_deg(const std::string& key, double& out_rad, double lo_deg = -1e300, double hi_deg = 1e300);
  /// Throws for the first key that no get() asked for.
  void finish() const;

  const std::string& file() const { return file_; }
  int line() const { return yaml_line(node_); }
  /// An InputError at the line of `key` (or of the map) with the field named.
  InputError error(const std::string& key, const std::string& what) const;
  std::string field(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string where_;
  std::set<std::string> known_;
};

}  // namespace fuselab
