#pragma once
/// \file Figures as PNG files, drawn by PLplot's C++ API through its cairo `pngcairo` device
/// (docs/toolchain.md). The module takes plain typed data — charts of points, lines and polygons in
/// world units, grids of coloured cells — and knows nothing of experiments. A figure is one page of
/// panels side by side; every panel's viewport and world window are PLplot's own (plgvpd, plgvpw),
/// returned with the PNG so that a reader (the tests) can find a world point's pixel.
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace fuselab::plot {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

/// Filled discs of `radius_px` at (x[i], y[i]) (world units of the panel).
struct Points {
  std::string label;  ///< legend entry; "" for none
  std::vector<double> x, y;
  Rgb color;
  double radius_px = 7.0;
};

/// A polyline through (x[i], y[i]).
struct Line {
  std::string label;  ///< legend entry; "" for none (the first line of a label carries it)
  std::vector<double> x, y;
  Rgb color;
  double width_px = 2.0;
  bool dashed = false;
};

/// A filled polygon (world units), drawn below lines and points.
struct Polygon {
  std::vector<double> x, y;
  Rgb fill{200, 200, 200};
};

enum class LegendAt { kNone, kTopRight, kTopLeft, kBottomRight, kOutsideRight };

/// A chart in world units: axes with labels (units in them), polygons, lines, then points on top.
struct Chart {
  std::string title, x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  bool log_y = false;      ///< y on a log10 axis (every y > 0)
  bool equal_scale = false;  ///< one world unit as long on both axes (a map)
  /// When not empty: the x axis has no numbers but these names at x = 0, 1, ... (categories).
  std::vector<std::string> x_categories;
  std::vector<Polygon> polygons;
  std::vector<Line> lines;
  std::vector<Points> points;
  LegendAt legend = LegendAt::kTopRight;
};

struct Cell {
  std::string text;
  Rgb fill{255, 255, 255};
  std::string note;  ///< a second, smaller line below the text ("" for none)
};

/// A grid of coloured cells with a text in each: cells[row][column], row 0 at the top.
struct Grid {
  std::string title, x_label, y_label;
  std::vector<std::string> columns, rows;
  std::vector<std::vector<Cell>> cells;
};

using Panel = std::variant<Chart, Grid>;

/// One PNG: `panels` laid out in `columns` columns (rows as many as needed), left to right, top to
/// bottom.
struct Figure {
  int width_px = 1200, height_px = 800;
  double char_height_px = 18.0;  ///< PLplot's character height, set with plschr in mm at the page's scale
  int columns = 1;
  std::vector<Panel> panels;
};

/// Where PLplot put a panel: its viewport in normalised device coordinates (plgvpd: 0..1, y up) and
/// its world window (plgvpw; log10 of y on a log axis). A world point (x, y) is at pixel
/// (device_x · width, (1 − device_y) · height), device_x = vx0 + (x − wx0) / (wx1 − wx0) · (vx1 − vx0).
struct PanelFrame {
  double device_x_min = 0, device_x_max = 0, device_y_min = 0, device_y_max = 0;
  double world_x_min = 0, world_x_max = 0, world_y_min = 0, world_y_max = 0;
  bool log_y = false;
};

struct Rendered {
  std::string png;  ///< the PNG file's bytes
  std::vector<PanelFrame> frames;  ///< one per panel, in order
  double char_height_px = 0;  ///< PLplot's character height after drawing (plgchr, mm → pixels by plgspa)
};

/// Draws the figure. Throws RunError when PLplot cannot write the PNG, std::invalid_argument when the
/// data cannot be drawn (an empty window, a non-positive y on a log axis, a ragged series).
Rendered render(const Figure& f);

/// render(f) written to `path` whole (core's write_file_atomic); returns what render gave.
Rendered write_png(const std::filesystem::path& path, const Figure& f);

}  // namespace fuselab::plot
