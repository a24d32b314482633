#pragma once
/// \file yaml_get(): YamlMap::get() that keeps the default when the key is absent.
///
/// In this build core's YamlMap::node() returns a *defined* null node for an absent key (yaml-cpp 0.7:
/// a default-constructed Node is defined), so YamlMap::get() reports "expected a single value" for a
/// key that is simply not there. Until core is fixed, behaviors read optional keys through this.
#include <string>
#include <utility>

#include "core/yaml.h"

namespace fuselab {

/// m.get(key, out, range...) when `key` is present; otherwise marks it known and keeps `out`.
template <typename T, typename... Range>
void yaml_get(YamlMap& m, const std::string& key, T& out, Range&&... range) {
  if (m.has(key)) m.get(key, out, std::forward<Range>(range)...);
  else (void)m.node(key);
}

}  // namespace fuselab
