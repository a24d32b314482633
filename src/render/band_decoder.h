#pragma once
/// \file Reading a fiducial's three colour bands (world/fiducial_code.h) from a camera image.
///
/// Pixels are classified to the four band colours by their chromaticity (the colour divided by its
/// brightest channel, which cancels shading): the nearest reference wins when it is close enough and
/// clearly nearer than the runner-up, else the pixel is "no band". The beacon is located as the run of
/// columns richest in band pixels nearest the wanted column; several columns through its middle are
/// decoded top to bottom, each needing one block of band pixels made of runs whose lengths are whole
/// multiples of a third of the block (equal neighbouring bands merge into one run) and, when the
/// caller knows it, a block height close to the expected one. An id is reported only when most
/// sampled columns agree and none disagrees.
#include <array>
#include <string>
#include <vector>

#include "render/image.h"

namespace fuselab {

/// Decoder thresholds.
struct BandDecoderConfig {
  int min_brightness = 30;          ///< brightest channel below this: no band (unit: 8-bit level)
  double min_saturation = 0.40;     ///< (max − min)/max below this: grey, no band
  double max_color_distance = 0.40;  ///< chromaticity distance to the nearest reference, at most
  double color_margin = 0.25;       ///< runner-up must be this much farther than the nearest
  int max_gap_px = 2;               ///< unclassified pixels tolerated inside a block (unit: pixels)
  int min_band_px = 4;              ///< a band shorter than this is not read (unit: pixels)
  double band_tolerance = 0.22;     ///< |run − k·block/3| ≤ this · block/3 for a whole k
  double height_tolerance = 0.25;   ///< |block − expected|/expected at most, when expected is given
  int columns = 7;                  ///< columns sampled through the beacon's middle
  double min_agreement = 0.8;       ///< fraction of sampled columns that must read the same id
};

/// One decoding attempt.
struct BandReading {
  bool ok = false;               ///< true when `id` was read
  int id = -1;                   ///< the id read, -1 when none
  std::array<int, 3> bands{{-1, -1, -1}};  ///< top, middle, bottom band colours
  int column = -1;               ///< middle column of the beacon in the image (unit: pixels)
  int top_row = -1;              ///< first row of the band block (unit: pixels)
  int bottom_row = -1;           ///< last row of the band block (unit: pixels)
  double agreement = 0.0;        ///< fraction of sampled columns that read `id`
  std::string reason;            ///< why nothing was read ("" when ok)
};

/// The band colour (0..3) of an RGB pixel, or -1 when it is none of them.
int classify_band_pixel(std::uint8_t r, std::uint8_t g, std::uint8_t b, const BandDecoderConfig& cfg = {});

/// Decodes one image column top to bottom. `expected_height_px` ≤ 0: no height check.
BandReading decode_band_column(const Image& image, int x, double expected_height_px = 0.0,
                               const BandDecoderConfig& cfg = {});

/// For every column of `image`, the number of its pixels that classify_band_pixel gives a band colour
/// (the same counts as calling it on every pixel, faster: dark and grey pixels are rejected by table).
std::vector<int> band_pixel_counts(const Image& image, const BandDecoderConfig& cfg = {});

/// Finds the beacon nearest column `near_x` and decodes several columns through its middle.
BandReading decode_fiducial_bands(const Image& image, int near_x, double expected_height_px = 0.0,
                                  const BandDecoderConfig& cfg = {});

}  // namespace fuselab
