#include "core/yaml.h"

#include <cmath>

#include "core/files.h"
#include "core/format.h"

namespace fuselab {

YAML::Node load_yaml_string(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax: " + e.msg);
  }
}

YAML::Node load_yaml_file(const std::string& path) { return load_yaml_string(read_file(path), path); }

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string where)
    : node_(node), file_(std::move(file)), where_(std::move(where)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    throw InputError(file_, yaml_line(node_), (where_.empty() ? std::string("document") : where_) + ": expected a map of keys");
}

InputError YamlMap::error(const std::string& key, const std::string& what) const {
  int line = yaml_line(node_);
  if (node_ && node_.IsMap()) {
    for (const auto& kv : node_) {
      if (kv.first.Scalar() == key) {
        line = yaml_line(kv.second.IsNull() ? kv.first : kv.second);
        break;
      }
    }
  }
  return InputError(file_, line, field(key) + ": " + what);
}

bool YamlMap::has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }

YAML::Node YamlMap::node(const std::string& key) {
  known_.insert(key);
  // an absent key is an undefined node (a default-constructed Node is a defined null in yaml-cpp 0.7)
  if (!has(key)) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

namespace {
std::string scalar_of(const YamlMap& m, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) throw m.error(key, "expected a single value");
  return n.Scalar();
}
}  // namespace

void YamlMap::get(const std::string& key, double& out, double lo, double hi) {
  const YAML::Node n = node(key);
  if (!n) return;
  double v;
  if (!parse_double(scalar_of(*this, n, key), v)) throw error(key, "expected a finite number, got '" + n.Scalar() + "'");
  if (v < lo || v > hi)
    throw error(key, "must be in [" + format_double(lo) + ", " + format_double(hi) + "], got " + n.Scalar());
  out = v;
}

void YamlMap::get(const std::string& key, int& out, int lo, int hi) {
  const YAML::Node n = node(key);
  if (!n) return;
  long long v;
  if (!parse_int(scalar_of(*this, n, key), v)) throw error(key, "expected a whole number, got '" + n.Scalar() + "'");
  if (v < lo || v > hi)
    throw error(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + n.Scalar());
  out = static_cast<int>(v);
}

void YamlMap::get(const std::string& key, unsigned long long& out) {
  const YAML::Node n = node(key);
  if (!n) return;
  long long v;
  if (!parse_int(scalar_of(*this, n, key), v) || v < 0)
    throw error(key, "expected a whole number ≥ 0, got '" + n.Scalar() + "'");
  out = static_cast<unsigned long long>(v);
}

void YamlMap::get(const std::string& key, bool& out) {
  const YAML::Node n = node(key);
  if (!n) return;
  const std::string s = scalar_of(*this, n, key);
  if (s == "true" || s == "yes" || s == "on") out = true;
  else if (s == "false" || s == "no" || s == "off") out = false;
  else throw error(key, "expected true or false, got '" + s + "'");
}

void YamlMap::get(const std::string& key, std::string& out) {
  const YAML::Node n = node(key);
  if (!n) return;
  out = scalar_of(*this, n, key);
}

void YamlMap::get(const std::string& key, std::vector<double>& out) {
  const YAML::Node n = node(key);
  if (!n) return;
  if (!n.IsSequence()) throw error(key, "expected a list of numbers");
  out.clear();
  for (const auto& e : n) {
    double v;
    if (!e.IsScalar() || !parse_double(e.Scalar(), v))
      throw InputError(file_, yaml_line(e), field(key) + ": expected a finite number in the list");
    out.push_back(v);
  }
}

void YamlMap::get_deg(const std::string& key, double& out_rad, double lo_deg, double hi_deg) {
  if (!has(key)) {
    known_.insert(key);
    return;
  }
  double deg = 0.0;
  get(key, deg, lo_deg, hi_deg);
  out_rad = deg * 3.14159265358979323846 / 180.0;
}

void YamlMap::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!known_.count(k)) throw InputError(file_, yaml_line(kv.first), "unknown key '" + field(k) + "'");
  }
}

}  // namespace fuselab
