#pragma once
/// \file The fiducial colour code: an id 0..63 is three colour bands (top, middle, bottom), each one of
/// four colours, id = b0·16 + b1·4 + b2 (b0 the top band). World authors write only the id; the renderer
/// paints the bands and the camera reads them back (sensors/camera_id.h).
#include <array>

#include "world/world_desc.h"

namespace fuselab {

/// Number of distinct fiducial ids (0..kFiducialIdCount-1).
inline constexpr int kFiducialIdCount = 64;
/// Number of band colours.
inline constexpr int kBandColorCount = 4;

/// Band colour indices.
enum BandColor : int { kBandRed = 0, kBandGreen = 1, kBandBlue = 2, kBandYellow = 3 };

/// The three bands of `id`, top first. Throws InputError when id is outside 0..63.
std::array<int, 3> fiducial_bands(int id);

/// The id of three bands (top first). Throws InputError when a band is outside 0..3.
int fiducial_id_from_bands(const std::array<int, 3>& bands);

/// The RGB colour painted for band colour `band` (0 red, 1 green, 2 blue, 3 yellow), alpha 1.
/// Throws InputError when band is outside 0..3.
Rgba band_color(int band);

/// A band colour's name ("red", "green", "blue", "yellow").
const char* band_color_name(int band);

}  // namespace fuselab
