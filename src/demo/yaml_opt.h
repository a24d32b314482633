#pragma once
/// \file Optional YAML fields for the demo module's config structs.
///
/// core's YamlMap::get() is meant to keep the default when a key is absent, but in this build an
/// absent key reaches the "expected a single value" check (YamlMap::node() returns a defined null
/// node). Until core fixes it, the demo module asks for a key only when it is there; finish() still
/// rejects unknown keys, since only present keys count.
#include <string>
#include <utility>

#include "core/yaml.h"

namespace fuselab {

/// m.get(key, out, range...) when `key` is present; otherwise `out` keeps its default.
template <typename T, typename... Range>
void yaml_opt(YamlMap& m, const std::string& key, T& out, Range&&... range) {
  if (m.has(key)) m.get(key, out, std::forward<Range>(range)...);
}

}  // namespace fuselab
