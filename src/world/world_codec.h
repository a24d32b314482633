#pragma once
/// \file A WorldDesc as bytes and back, exactly: every double keeps its bits. Lets a helper process
/// hand the worlds it parsed to its parent (sdf_loader.h, prefetch_sdf_worlds).
#include <string>

#include "world/world_desc.h"

namespace fuselab {

/// The bytes of `w`: read back by decode_world into a WorldDesc equal to `w` in every field.
std::string encode_world(const WorldDesc& w);

/// The WorldDesc that encode_world wrote. Throws std::runtime_error when `bytes` are cut short,
/// have bytes left over, or hold a value no WorldDesc has (an unknown geometry type).
WorldDesc decode_world(const std::string& bytes);

}  // namespace fuselab
