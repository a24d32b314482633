#include "behaviors/fusion.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/error.h"
#include "core/format.h"

namespace fuselab {
namespace {

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t')) --b;
  return s.substr(a, b - a);
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

std::optional<double> WeightedBehaviors::weight(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return weights[i];
  return std::nullopt;
}

void WeightedBehaviors::add(const std::string& name, double w, const std::string& flag) {
  if (weight(name)) throw InputError(flag, 0, "behavior '" + name + "' given twice");
  if (!std::isfinite(w)) throw InputError(flag, 0, "weight of '" + name + "' must be a finite number");
  if (w < 0.0) throw InputError(flag, 0, "weight of '" + name + "' must be ≥ 0, got " + format_double(w));
  names.push_back(name);
  weights.push_back(w);
}

WeightedBehaviors parse_weights(const std::string& text, const std::vector<std::string>& known, const std::string& flag) {
  WeightedBehaviors out;
  if (trim(text).empty()) throw InputError(flag, 0, "expected name=weight[,name=weight...], got nothing");
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string item = trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    const std::size_t eq = item.find('=');
    if (item.empty() || eq == std::string::npos)
      throw InputError(flag, 0, "expected name=weight, got '" + item + "'");
    const std::string name = trim(item.substr(0, eq));
    const std::string value = trim(item.substr(eq + 1));
    if (!known.empty() && std::find(known.begin(), known.end(), name) == known.end())
      throw InputError(flag, 0, "unknown behavior '" + name + "' (known: " + join(known) + ")");
    double w;
    if (!parse_double_any(value, w)) throw InputError(flag, 0, "weight of '" + name + "': '" + value + "' is not a number");
    out.add(name, w, flag);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

Vec2 fuse(const std::vector<Vec2>& vectors_R, const std::vector<double>& weights) {
  assert(vectors_R.size() == weights.size());
  Vec2 f;
  for (std::size_t i = 0; i < vectors_R.size(); ++i) f += vectors_R[i] * weights[i];
  return f;
}

}  // namespace fuselab
