// plot: figures drawn by PLplot through pngcairo, decoded with render's libpng reader. Markers of known
// colours at known world coordinates are found at the pixels PLplot's own viewport and window
// (plgvpd, plgvpw, returned per panel) put them, on a linear, a log and an equal-scale axis, in a
// figure of two columns; grid cells have their colour; the character height PLplot reports (plgchr)
// is the one asked for; the same figure gives the same bytes.
#include "plot/plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/files.h"
#include "render/image.h"

namespace fuselab::plot {
namespace {

namespace fs = std::filesystem;

const Rgb kRed{200, 30, 40}, kBlue{20, 90, 200}, kGreen{40, 160, 60}, kGrey{180, 180, 180};

// The PNG's bytes decoded (libpng, render/image.h).
Image decode(const std::string& png) {
  const fs::path p = fs::temp_directory_path() / ("fuselab-plot-test-" + std::to_string(::getpid()) + ".png");
  write_file_atomic(p, png);
  Image img = read_png(p);
  fs::remove(p);
  return img;
}

// The pixel of world point (x, y) in a panel, by PLplot's viewport (normalised device coordinates, y
// up) and window; y in log10 on a log axis. Row 0 of the image is the top of the page.
struct Pixel {
  int x, y;
};
Pixel pixel_of(const PanelFrame& f, double x, double y, int width, int height) {
  const double wy = f.log_y ? std::log10(y) : y;
  const double dx = f.device_x_min + (x - f.world_x_min) / (f.world_x_max - f.world_x_min) * (f.device_x_max - f.device_x_min);
  const double dy = f.device_y_min + (wy - f.world_y_min) / (f.world_y_max - f.world_y_min) * (f.device_y_max - f.device_y_min);
  return {static_cast<int>(std::floor(dx * width)), static_cast<int>(std::floor((1.0 - dy) * height))};
}

std::array<std::uint8_t, 3> rgb(const Rgb& c) { return {c.r, c.g, c.b}; }

Figure test_figure() {
  Chart linear;
  linear.title = "linear";
  linear.x_label = "x (m)";
  linear.y_label = "y (m)";
  linear.x_min = 0, linear.x_max = 10, linear.y_min = 0, linear.y_max = 5;
  linear.points.push_back({"red", {2.0, 8.0}, {1.0, 2.0}, kRed, 8.0});
  linear.points.push_back({"blue", {5.0}, {2.5}, kBlue, 8.0});
  linear.lines.push_back({"grey line", {0.0, 10.0}, {0.5, 0.5}, kGrey, 2.0, false});
  Chart log;
  log.title = "log";
  log.x_label = "width (m)";
  log.y_label = "weight (1)";
  log.x_min = 0.5, log.x_max = 2.5, log.y_min = 0.1, log.y_max = 1000, log.log_y = true;
  log.points.push_back({"green", {1.0, 2.0}, {100.0, 0.5}, kGreen, 8.0});
  log.legend = LegendAt::kOutsideRight;
  Chart map;
  map.title = "map";
  map.x_label = "x (m)";
  map.y_label = "y (m)";
  map.x_min = -4, map.x_max = 8, map.y_min = -2, map.y_max = 2, map.equal_scale = true;
  map.polygons.push_back({{-1, 1, 1, -1}, {-1, -1, 1, 1}, kGrey});
  map.points.push_back({"", {6.0}, {-1.0}, kBlue, 8.0});
  Grid grid;
  grid.title = "grid";
  grid.x_label = "start";
  grid.y_label = "trained on";
  grid.columns = {"a", "b"};
  grid.rows = {"one", "two"};
  grid.cells = {{{"1/1", kGreen, ""}, {"0/1", kRed, ""}}, {{"2/2", kBlue, ""}, {"", kGrey, ""}}};
  Figure f;
  f.width_px = 1200;
  f.height_px = 900;
  f.char_height_px = 17;
  f.columns = 2;
  f.panels = {linear, log, map, grid};
  return f;
}

TEST(Plot, MarkersAreAtThePixelsPlplotsTransformGivesTheirWorldCoordinates) {
  const Figure f = test_figure();
  const Rendered r = render(f);
  const Image img = decode(r.png);
  ASSERT_EQ(img.width, 1200);
  ASSERT_EQ(img.height, 900);
  ASSERT_EQ(r.frames.size(), 4u);
  struct Probe {
    std::size_t panel;
    double x, y;
    Rgb color;
  };
  const std::vector<Probe> probes = {{0, 2.0, 1.0, kRed},   {0, 8.0, 2.0, kRed},  {0, 5.0, 2.5, kBlue}, {1, 1.0, 100.0, kGreen},
                                     {1, 2.0, 0.5, kGreen}, {2, 6.0, -1.0, kBlue}, {2, 0.0, 0.0, kGrey}};
  for (const Probe& p : probes) {
    const Pixel px = pixel_of(r.frames[p.panel], p.x, p.y, img.width, img.height);
    ASSERT_TRUE(img.inside(px.x, px.y));
    EXPECT_EQ(img.pixel(px.x, px.y), rgb(p.color)) << "panel " << p.panel << " (" << p.x << ", " << p.y << ") at pixel " << px.x
                                                   << "," << px.y;
  }
  // 20 pixels beside a marker is the white background: the colour above is the marker's, not a fill
  const Pixel beside = pixel_of(r.frames[0], 2.0, 1.0, img.width, img.height);
  EXPECT_EQ(img.pixel(beside.x + 20, beside.y), (std::array<std::uint8_t, 3>{255, 255, 255}));
  // the panels sit where the layout puts them: the first left of the second, the map below both
  EXPECT_LT(r.frames[0].device_x_max, r.frames[1].device_x_min);
  EXPECT_LT(r.frames[2].device_y_max, r.frames[0].device_y_min);
  // the map's scale is equal: a metre as many pixels along x as along y
  const PanelFrame& m = r.frames[2];
  const double px_per_m_x = (m.device_x_max - m.device_x_min) * img.width / (m.world_x_max - m.world_x_min);
  const double px_per_m_y = (m.device_y_max - m.device_y_min) * img.height / (m.world_y_max - m.world_y_min);
  EXPECT_NEAR(px_per_m_x, px_per_m_y, 0.01 * px_per_m_x);
}

TEST(Plot, GridCellsHaveTheirColours) {
  const Rendered r = render(test_figure());
  const Image img = decode(r.png);
  const PanelFrame& g = r.frames[3];
  EXPECT_EQ(g.world_x_max - g.world_x_min, 2.0);  // two columns, two rows: one world unit a cell
  EXPECT_EQ(g.world_y_max - g.world_y_min, 2.0);
  // a quarter of a cell in from its lower left corner (the count sits in its middle): row 0 is at the top
  auto at = [&](int row, int col) {
    const Pixel p = pixel_of(g, col + 0.25, (2 - row - 1) + 0.25, img.width, img.height);
    return img.pixel(p.x, p.y);
  };
  EXPECT_EQ(at(0, 0), rgb(kGreen));
  EXPECT_EQ(at(0, 1), rgb(kRed));
  EXPECT_EQ(at(1, 0), rgb(kBlue));
  EXPECT_EQ(at(1, 1), rgb(kGrey));
}

TEST(Plot, TheCharacterHeightPlplotReportsIsTheOneAskedFor) {
  Figure f = test_figure();
  for (double asked : {12.0, 17.0, 24.0}) {
    f.char_height_px = asked;
    const Rendered r = render(f);
    EXPECT_NEAR(r.char_height_px, asked, 1e-6 * asked);
  }
}

TEST(Plot, TheSameFigureGivesTheSameBytes) {
  const Figure f = test_figure();
  const std::string a = render(f).png, b = render(f).png;
  EXPECT_EQ(a, b);
  // and a different figure different bytes
  Figure g = f;
  std::get<Chart>(g.panels[0]).points[0].y[0] = 2.0;
  EXPECT_NE(render(g).png, a);
}

TEST(Plot, WritePngWritesTheRenderedBytesWhole) {
  const fs::path dir = fs::temp_directory_path() / ("fuselab-plot-write-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Rendered r = write_png(dir / "f.png", test_figure());
  EXPECT_EQ(read_file(dir / "f.png"), r.png);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);  // no temporary left beside it
  fs::remove_all(dir);
}

TEST(Plot, DataThatCannotBeDrawnIsRefused) {
  Figure f = test_figure();
  std::get<Chart>(f.panels[1]).points[0].y[0] = 0.0;  // zero on a log axis
  EXPECT_THROW(render(f), std::invalid_argument);
  f = test_figure();
  std::get<Chart>(f.panels[0]).points[0].y.pop_back();  // ragged series
  EXPECT_THROW(render(f), std::invalid_argument);
  f = test_figure();
  std::get<Grid>(f.panels[3]).cells[1].pop_back();  // ragged grid
  EXPECT_THROW(render(f), std::invalid_argument);
  f = test_figure();
  std::get<Chart>(f.panels[0]).x_max = 0;  // empty window
  EXPECT_THROW(render(f), std::invalid_argument);
}

}  // namespace
}  // namespace fuselab::plot
