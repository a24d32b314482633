#pragma once
/// \file 2-D drawing on an Image (overlays of snapshots): blended lines, discs, arrows, rectangles,
/// a 5×7 pixel font and image insets. Coordinates are continuous pixels (x right, y down); everything
/// is clipped to the image.
#include <string>

#include "render/image.h"
#include "world/world_desc.h"

namespace fuselab {

/// Blends `color` (alpha = opacity) into pixel (x, y) when it is inside the image.
void blend_pixel(Image& img, int x, int y, const Rgba& color);
/// A line of `width_px` from (x0, y0) to (x1, y1).
void draw_line(Image& img, double x0, double y0, double x1, double y1, const Rgba& color, double width_px = 1.0);
/// A filled disc.
void draw_disc(Image& img, double cx, double cy, double radius_px, const Rgba& color);
/// A ring: every pixel whose centre is within width_px/2 of the circle of `radius_px` around (cx, cy).
void draw_ring(Image& img, double cx, double cy, double radius_px, double width_px, const Rgba& color);
/// An arrow from (x0, y0) to (x1, y1) with a head of `head_px`.
void draw_arrow(Image& img, double x0, double y0, double x1, double y1, const Rgba& color, double width_px = 2.0,
                double head_px = 8.0);
/// A filled axis-aligned rectangle [x0, x1) × [y0, y1).
void fill_rect(Image& img, int x0, int y0, int x1, int y1, const Rgba& color);
/// Text in a 5×7 font (upper case, digits, - _ . = : / + and space; lower case drawn as upper case),
/// top-left at (x, y), each font pixel `scale` image pixels. Returns the width drawn (unit: pixels).
int draw_text(Image& img, int x, int y, const std::string& text, const Rgba& color, int scale = 1);
/// Copies `src` into `dst` with its top-left at (x, y), with a 1-pixel frame of `frame` colour.
void blit(Image& dst, const Image& src, int x, int y, const Rgba& frame = {0, 0, 0, 1});

}  // namespace fuselab
