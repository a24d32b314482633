#pragma once
/// \file SDF worlds through libsdformat (the subset in docs/formats.md): static and dynamic models,
/// box/cylinder/sphere/plane/mesh geometry, <laser_retro>, <fuselab:fiducial id="N"/>, visual colours.
#include <string>

#include "world/world_desc.h"

namespace fuselab {

/// Loads an SDF world file. Every problem (malformed XML, libsdformat's own errors, sizes that are
/// not positive numbers, a fiducial id outside 0..63, a missing mesh, an unknown geometry) throws
/// InputError(file, line, message); libsdformat's console output is captured into that message.
WorldDesc load_sdf_world(const std::string& path);

/// The same from text; `file` names it in messages and resolves relative mesh paths.
WorldDesc parse_sdf_world(const std::string& sdf_text, const std::string& file);

}  // namespace fuselab
