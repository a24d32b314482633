#include "plot/plot.h"

#include <plplot/plstream.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "core/error.h"
#include "core/files.h"

namespace fuselab::plot {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The colours of a figure as PLplot's cmap0: 0 the white background, 1 black (axes, text), then every
// colour the data uses, in the order first met.
class Palette {
 public:
  Palette() : colors_{{255, 255, 255}, {0, 0, 0}} {}
  int index(const Rgb& c) {
    const auto it = std::find(colors_.begin(), colors_.end(), c);
    if (it != colors_.end()) return static_cast<int>(it - colors_.begin());
    colors_.push_back(c);
    return static_cast<int>(colors_.size()) - 1;
  }
  void install(plstream& pls) const {
    pls.scmap0n(static_cast<PLINT>(colors_.size()));
    for (std::size_t i = 0; i < colors_.size(); ++i) pls.scol0(static_cast<PLINT>(i), colors_[i].r, colors_[i].g, colors_[i].b);
  }

 private:
  std::vector<Rgb> colors_;
};

void collect(Palette& p, const Panel& panel) {
  if (const Chart* c = std::get_if<Chart>(&panel)) {
    for (const auto& g : c->polygons) p.index(g.fill);
    for (const auto& l : c->lines) p.index(l.color);
    for (const auto& s : c->points) p.index(s.color);
  } else {
    for (const auto& row : std::get<Grid>(panel).cells)
      for (const auto& cell : row) p.index(cell.fill);
  }
}

void check_series(const std::vector<double>& x, const std::vector<double>& y, bool log_y) {
  if (x.size() != y.size()) throw std::invalid_argument("plot: a series has " + std::to_string(x.size()) + " x and " +
                                                       std::to_string(y.size()) + " y values");
  if (log_y)
    for (double v : y)
      if (!(v > 0)) throw std::invalid_argument("plot: a y value " + std::to_string(v) + " on a log axis");
}

// The panel's y in PLplot's world (log10 on a log axis).
std::vector<PLFLT> world_y(const std::vector<double>& y, bool log_y) {
  std::vector<PLFLT> out(y.begin(), y.end());
  if (log_y)
    for (auto& v : out) v = std::log10(v);
  return out;
}

// The page: its size in mm (plgspa of the one subpage) and the character height in normalised units.
struct Page {
  double width_mm = 0, height_mm = 0;
  double char_mm = 0;
  double ch_x() const { return char_mm / width_mm; }
  double ch_y() const { return char_mm / height_mm; }
};

struct Box {
  double x0, x1, y0, y1;  // normalised device coordinates
};

// PLplot's frame of the panel just drawn.
PanelFrame frame_of(plstream& pls, bool log_y) {
  PanelFrame f;
  pls.gvpd(f.device_x_min, f.device_x_max, f.device_y_min, f.device_y_max);
  pls.gvpw(f.world_x_min, f.world_x_max, f.world_y_min, f.world_y_max);
  f.log_y = log_y;
  return f;
}

void legend(plstream& pls, Palette& pal, const Chart& c) {
  struct Entry {
    std::string text;
    bool line;
    int color;
    double width;
    bool dashed;
  };
  std::vector<Entry> entries;
  auto seen = [&](const std::string& t) {
    return std::any_of(entries.begin(), entries.end(), [&](const Entry& e) { return e.text == t; });
  };
  for (const auto& l : c.lines)
    if (!l.label.empty() && !seen(l.label)) entries.push_back({l.label, true, pal.index(l.color), l.width_px, l.dashed});
  for (const auto& s : c.points)
    if (!s.label.empty() && !seen(s.label)) entries.push_back({s.label, false, pal.index(s.color), 0, false});
  if (entries.empty() || c.legend == LegendAt::kNone) return;
  const std::size_t n = entries.size();
  std::vector<PLINT> opt(n), text_colors(n, 1), colors(n), styles(n), numbers(n, 1);
  std::vector<PLFLT> widths(n), scales(n, 1.0);
  std::vector<const char*> text(n), symbols(n);
  static const char* kDisc = "\u25CF";
  for (std::size_t i = 0; i < n; ++i) {
    opt[i] = entries[i].line ? PL_LEGEND_LINE : PL_LEGEND_SYMBOL;
    colors[i] = entries[i].color;
    styles[i] = entries[i].dashed ? 2 : 1;
    widths[i] = entries[i].width;
    text[i] = entries[i].text.c_str();
    symbols[i] = kDisc;
  }
  PLINT position = PL_POSITION_VIEWPORT;
  switch (c.legend) {
    case LegendAt::kTopRight: position |= PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_RIGHT; break;
    case LegendAt::kTopLeft: position |= PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT; break;
    case LegendAt::kBottomRight: position |= PL_POSITION_INSIDE | PL_POSITION_BOTTOM | PL_POSITION_RIGHT; break;
    case LegendAt::kOutsideRight: position |= PL_POSITION_OUTSIDE | PL_POSITION_RIGHT; break;
    case LegendAt::kNone: return;
  }
  PLFLT w = 0, h = 0;
  pls.legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, 0.02, 0.02, 0.06, 0, 1, 1, 0, 0,
             static_cast<PLINT>(n), opt.data(), 1.0, 1.0, 2.0, 0.0, text_colors.data(), text.data(), nullptr, nullptr,
             nullptr, nullptr, colors.data(), styles.data(), widths.data(), colors.data(), scales.data(), numbers.data(),
             symbols.data());
}

PanelFrame draw_chart(plstream& pls, Palette& pal, const Page& page, Box b, const Chart& c) {
  if (!(c.x_max > c.x_min) || !(c.y_max > c.y_min) || (c.log_y && !(c.y_min > 0)))
    throw std::invalid_argument("plot: chart '" + c.title + "' has an empty window");
  for (const auto& g : c.polygons) check_series(g.x, g.y, c.log_y);
  for (const auto& l : c.lines) check_series(l.x, l.y, c.log_y);
  for (const auto& s : c.points) check_series(s.x, s.y, c.log_y);
  const double wy0 = c.log_y ? std::log10(c.y_min) : c.y_min, wy1 = c.log_y ? std::log10(c.y_max) : c.y_max;
  // margins in character heights: numbers and the y label on the left, the x label below, the title on top
  b.x0 += 6.5 * page.ch_x();
  b.x1 -= (c.legend == LegendAt::kOutsideRight ? 0.33 * (b.x1 - b.x0) : 1.5 * page.ch_x());
  b.y0 += 4.0 * page.ch_y();
  b.y1 -= 2.5 * page.ch_y();
  if (c.equal_scale) {  // shrink one side so that a world unit is as long on both axes
    const double w_mm = (b.x1 - b.x0) * page.width_mm, h_mm = (b.y1 - b.y0) * page.height_mm;
    const double aspect = (wy1 - wy0) / (c.x_max - c.x_min);
    if (h_mm / w_mm > aspect) {
      const double h = w_mm * aspect / page.height_mm, mid = 0.5 * (b.y0 + b.y1);
      b.y0 = mid - 0.5 * h, b.y1 = mid + 0.5 * h;
    } else {
      const double w = h_mm / aspect / page.width_mm, mid = 0.5 * (b.x0 + b.x1);
      b.x0 = mid - 0.5 * w, b.x1 = mid + 0.5 * w;
    }
  }
  pls.vpor(b.x0, b.x1, b.y0, b.y1);
  pls.wind(c.x_min, c.x_max, wy0, wy1);
  for (const auto& g : c.polygons) {
    if (g.x.size() < 3) continue;
    pls.col0(pal.index(g.fill));
    const std::vector<PLFLT> x(g.x.begin(), g.x.end()), y = world_y(g.y, c.log_y);
    pls.fill(static_cast<PLINT>(x.size()), x.data(), y.data());
  }
  for (const auto& l : c.lines) {
    if (l.x.size() < 2) continue;
    pls.col0(pal.index(l.color));
    pls.width(l.width_px);
    pls.lsty(l.dashed ? 2 : 1);
    const std::vector<PLFLT> x(l.x.begin(), l.x.end()), y = world_y(l.y, c.log_y);
    pls.line(static_cast<PLINT>(x.size()), x.data(), y.data());
  }
  pls.lsty(1);
  pls.width(1.0);
  return frame_of(pls, c.log_y);
}

// The discs of a chart, on top of its lines: a 32-gon of radius_px around each point.
void draw_points(plstream& pls, Palette& pal, const Chart& c, const PanelFrame& f, int width_px, int height_px) {
  const double px_x = (f.world_x_max - f.world_x_min) / ((f.device_x_max - f.device_x_min) * width_px);
  const double px_y = (f.world_y_max - f.world_y_min) / ((f.device_y_max - f.device_y_min) * height_px);
  for (const auto& s : c.points) {
    pls.col0(pal.index(s.color));
    const std::vector<PLFLT> ys = world_y(s.y, c.log_y);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      PLFLT x[32], y[32];
      for (int k = 0; k < 32; ++k) {
        const double a = 2 * kPi * k / 32;
        x[k] = s.x[i] + s.radius_px * px_x * std::cos(a);
        y[k] = ys[i] + s.radius_px * px_y * std::sin(a);
      }
      pls.fill(32, x, y);
    }
  }
}

void draw_axes(plstream& pls, const Chart& c) {
  pls.col0(1);
  if (c.x_categories.empty()) {
    pls.box("bcnst", 0, 0, c.log_y ? "bclnstv" : "bcnstv", 0, 0);
  } else {
    pls.box("bc", 0, 0, c.log_y ? "bclnstv" : "bcnstv", 0, 0);
    for (std::size_t i = 0; i < c.x_categories.size(); ++i) {
      const double pos = (static_cast<double>(i) - c.x_min) / (c.x_max - c.x_min);
      pls.mtex("b", 1.5, pos, 0.5, c.x_categories[i].c_str());
    }
  }
  pls.mtex("t", 1.0, 0.5, 0.5, c.title.c_str());
  pls.mtex("b", 3.0, 0.5, 0.5, c.x_label.c_str());
  pls.mtex("l", 5.0, 0.5, 0.5, c.y_label.c_str());
}

PanelFrame draw_grid(plstream& pls, Palette& pal, const Page& page, Box b, const Grid& g) {
  const std::size_t nr = g.rows.size(), nc = g.columns.size();
  if (nr == 0 || nc == 0 || g.cells.size() != nr)
    throw std::invalid_argument("plot: grid '" + g.title + "' has no cells or a ragged row");
  for (const auto& row : g.cells)
    if (row.size() != nc) throw std::invalid_argument("plot: grid '" + g.title + "' has a ragged row");
  std::size_t longest = 0;
  for (const auto& r : g.rows) longest = std::max(longest, r.size());
  const double label_chars = 0.8 * static_cast<double>(longest) + 1.5;
  b.x0 += (label_chars + 2.0) * page.ch_x();
  b.x1 -= 1.5 * page.ch_x();
  b.y0 += 4.0 * page.ch_y();
  b.y1 -= 2.5 * page.ch_y();
  pls.vpor(b.x0, b.x1, b.y0, b.y1);
  pls.wind(0, static_cast<PLFLT>(nc), 0, static_cast<PLFLT>(nr));
  for (std::size_t r = 0; r < nr; ++r)
    for (std::size_t k = 0; k < nc; ++k) {
      const PLFLT x0 = static_cast<PLFLT>(k), y0 = static_cast<PLFLT>(nr - r - 1);
      PLFLT x[4] = {x0, x0 + 1, x0 + 1, x0}, y[4] = {y0, y0, y0 + 1, y0 + 1};
      pls.col0(pal.index(g.cells[r][k].fill));
      pls.fill(4, x, y);
      pls.col0(1);
      PLFLT xl[5] = {x0, x0 + 1, x0 + 1, x0, x0}, yl[5] = {y0, y0, y0 + 1, y0 + 1, y0};
      pls.line(5, xl, yl);
      const Cell& cell = g.cells[r][k];
      if (cell.note.empty()) {
        pls.ptex(x0 + 0.5, y0 + 0.5, 1, 0, 0.5, cell.text.c_str());
      } else {  // the text above the middle, the note below it, smaller
        pls.ptex(x0 + 0.5, y0 + 0.62, 1, 0, 0.5, cell.text.c_str());
        pls.schr(0, 0.75);
        pls.ptex(x0 + 0.5, y0 + 0.3, 1, 0, 0.5, cell.note.c_str());
        pls.schr(0, 1.0);
      }
    }
  pls.col0(1);
  for (std::size_t k = 0; k < nc; ++k)
    pls.mtex("b", 1.5, (static_cast<double>(k) + 0.5) / static_cast<double>(nc), 0.5, g.columns[k].c_str());
  for (std::size_t r = 0; r < nr; ++r)
    pls.mtex("lv", 0.8, (static_cast<double>(nr - r) - 0.5) / static_cast<double>(nr), 1.0, g.rows[r].c_str());
  pls.mtex("t", 1.0, 0.5, 0.5, g.title.c_str());
  pls.mtex("b", 3.0, 0.5, 0.5, g.x_label.c_str());
  pls.mtex("l", label_chars + 1.0, 0.5, 0.5, g.y_label.c_str());
  return frame_of(pls, false);
}

// A temporary file for the device, removed however render leaves.
struct TempPng {
  std::filesystem::path path;
  TempPng() {
    static std::atomic<int> counter{0};
    path = std::filesystem::temp_directory_path() /
           ("fuselab-plot-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".png");
    register_temp_file(path);
  }
  ~TempPng() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
    unregister_temp_file(path);
  }
};

}  // namespace

Rendered render(const Figure& f) {
  if (f.width_px <= 0 || f.height_px <= 0 || f.columns <= 0 || f.panels.empty())
    throw std::invalid_argument("plot: a figure needs a size, columns and panels");
  Palette pal;
  for (const auto& p : f.panels) collect(pal, p);
  const TempPng tmp;
  Rendered out;
  {
    plstream pls;
    pls.sdev("pngcairo");
    pls.sfnam(tmp.path.c_str());
    pls.spage(0, 0, f.width_px, f.height_px, 0, 0);
    pal.install(pls);
    pls.init();
    pls.adv(0);
    Page page;
    PLFLT sx0, sx1, sy0, sy1;
    pls.gspa(sx0, sx1, sy0, sy1);  // the whole page in mm
    page.width_mm = sx1 - sx0;
    page.height_mm = sy1 - sy0;
    const double px_per_mm = f.width_px / page.width_mm;
    page.char_mm = f.char_height_px / px_per_mm;
    pls.schr(page.char_mm, 1.0);
    const int cols = f.columns, rows = (static_cast<int>(f.panels.size()) + cols - 1) / cols;
    for (std::size_t i = 0; i < f.panels.size(); ++i) {
      const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
      const Box cell{static_cast<double>(col) / cols, static_cast<double>(col + 1) / cols,
                     1.0 - static_cast<double>(row + 1) / rows, 1.0 - static_cast<double>(row) / rows};
      if (const Chart* c = std::get_if<Chart>(&f.panels[i])) {
        const PanelFrame fr = draw_chart(pls, pal, page, cell, *c);
        draw_points(pls, pal, *c, fr, f.width_px, f.height_px);
        draw_axes(pls, *c);
        legend(pls, pal, *c);
        out.frames.push_back(frame_of(pls, c->log_y));
      } else {
        out.frames.push_back(draw_grid(pls, pal, page, cell, std::get<Grid>(f.panels[i])));
      }
    }
    PLFLT def_mm = 0, ht_mm = 0;
    pls.gchr(def_mm, ht_mm);
    out.char_height_px = ht_mm * px_per_mm;
  }  // the stream ends here and the device writes the file
  try {
    out.png = read_file(tmp.path);
  } catch (const InputError&) {
    throw RunError("plot: PLplot's pngcairo device wrote no PNG");
  }
  if (out.png.size() < 8 || out.png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) throw RunError("plot: PLplot's pngcairo device wrote no PNG");
  return out;
}

Rendered write_png(const std::filesystem::path& path, const Figure& f) {
  Rendered r = render(f);
  write_file_atomic(path, r.png);
  return r;
}

}  // namespace fuselab::plot
