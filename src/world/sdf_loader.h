#pragma once
/// \file SDF worlds through libsdformat (the subset in docs/formats.md): static and dynamic models,
/// box/cylinder/sphere/plane/mesh geometry, <laser_retro>, <fuselab:fiducial id="N"/>, visual colours.
#include <string>
#include <utility>
#include <vector>

#include "world/world_desc.h"

namespace fuselab {

/// Loads an SDF world file. Every problem (malformed XML, libsdformat's own errors, sizes that are
/// not positive numbers, a fiducial id outside 0..63, a missing mesh, an unknown geometry) throws
/// InputError(file, line, message); libsdformat's console output is captured into that message.
WorldDesc load_sdf_world(const std::string& path);

/// The same from text; `file` names it in messages and resolves relative mesh paths.
WorldDesc parse_sdf_world(const std::string& sdf_text, const std::string& file);

/// parse_sdf_world through the world cache keyed by `name` and the whole text (world_cache.h): the
/// same text from the same code is parsed once. load_sdf_world's second half (`name` is the path); a
/// world that is in no file (a generated one) comes here directly, named.
WorldDesc load_sdf_text(const std::string& sdf_text, const std::string& name);

/// What a parse read besides the world's text and name: how each mesh URI resolved, in order. With
/// `complete` false the parse also followed an <include>, whose files libsdformat read itself.
struct SdfInputs {
  std::vector<std::pair<std::string, std::string>> mesh_uris;  ///< (URI, resolved path)
  bool complete = true;
};
/// parse_sdf_world that also says, in `inputs` (when not null), what it read (world_cache.h).
WorldDesc parse_sdf_world(const std::string& sdf_text, const std::string& file, SdfInputs* inputs);
/// Resolves a mesh URI as parsing `file` would now: the same candidates in the same order.
std::string resolve_sdf_uri(const std::string& uri, const std::string& file);

}  // namespace fuselab
