#pragma once
/// \file A WorldDesc as bytes and back, exactly: every double keeps its bits. Lets a helper process
/// hand the worlds it parsed to its parent (world_prefetch.h).
#include <cstddef>
#include <string>

#include "world/world_desc.h"

namespace fuselab {

/// The bytes of `w`: read back by decode_world into a WorldDesc equal to `w` in every field.
std::string encode_world(const WorldDesc& w);

/// The WorldDesc that encode_world wrote. Throws std::runtime_error when `bytes` are cut short,
/// have bytes left over, or hold a value no WorldDesc has (an unknown geometry type), and InputError
/// when the world they hold fails check_world_desc (world_check.h).
WorldDesc decode_world(const std::string& bytes);

/// Appends `s` with its length in front: how encode_world writes a string, for framing its output
/// with other strings.
void append_framed(std::string& out, const std::string& s);
/// Reads at `at` what append_framed wrote, and moves `at` past it; false (and `at` unspecified) when
/// `in` is cut short there.
bool read_framed(const std::string& in, std::size_t& at, std::string& s);

}  // namespace fuselab
