#include "world/fiducial_code.h"

#include <string>

#include "core/error.h"

namespace fuselab {

std::array<int, 3> fiducial_bands(int id) {
  if (id < 0 || id >= kFiducialIdCount)
    throw InputError("fiducial id " + std::to_string(id) + " is outside 0..63");
  return {id / 16, (id / 4) % 4, id % 4};
}

int fiducial_id_from_bands(const std::array<int, 3>& bands) {
  for (int b : bands)
    if (b < 0 || b >= kBandColorCount) throw InputError("fiducial band colour " + std::to_string(b) + " is outside 0..3");
  return bands[0] * 16 + bands[1] * 4 + bands[2];
}

Rgba band_color(int band) {
  // Saturated primaries, chosen so that after normalising by the brightest channel (what the camera
  // decoder does to cancel shading) every pair differs by ≥ 0.8 in at least one channel.
  switch (band) {
    case kBandRed: return {0.85f, 0.08f, 0.08f, 1.0f};
    case kBandGreen: return {0.08f, 0.75f, 0.12f, 1.0f};
    case kBandBlue: return {0.10f, 0.18f, 0.90f, 1.0f};
    case kBandYellow: return {0.90f, 0.85f, 0.08f, 1.0f};
    default: break;
  }
  throw InputError("fiducial band colour " + std::to_string(band) + " is outside 0..3");
}

const char* band_color_name(int band) {
  switch (band) {
    case kBandRed: return "red";
    case kBandGreen: return "green";
    case kBandBlue: return "blue";
    case kBandYellow: return "yellow";
    default: return "?";
  }
}

}  // namespace fuselab
