#include "render/band_decoder.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "world/fiducial_code.h"

namespace fuselab {
namespace {

struct Chroma {
  double c[3];
};

Chroma chroma_of(double r, double g, double b) {
  const double m = std::max({r, g, b});
  return {{r / m, g / m, b / m}};
}

double dist(const Chroma& a, const Chroma& b) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (a.c[k] - b.c[k]) * (a.c[k] - b.c[k]);
  return std::sqrt(s);
}

const std::array<Chroma, 4>& references() {
  static const std::array<Chroma, 4> refs = [] {
    std::array<Chroma, 4> r{};
    for (int i = 0; i < 4; ++i) {
      const Rgba c = band_color(i);
      r[static_cast<std::size_t>(i)] = chroma_of(c[0], c[1], c[2]);
    }
    return r;
  }();
  return refs;
}

// classify_band_pixel with a fast, exact reject of dark and grey pixels and a memo of the rest: the
// same label for every pixel, at a fraction of the cost when most pixels are sky, floor and walls.
class PixelClassifier {
 public:
  explicit PixelClassifier(const BandDecoderConfig& cfg) : cfg_(cfg) {
    // min_diff_[mx]: the smallest mx − mn that passes classify_band_pixel's brightness and saturation
    // tests (the same double expressions, so the same answers); 256 when none does.
    for (int mx = 0; mx < 256; ++mx) {
      int d = 256;
      if (!(mx < cfg.min_brightness || mx == 0))
        for (d = 0; d <= mx; ++d)
          if (!(static_cast<double>(d) / mx < cfg.min_saturation)) break;
      min_diff_[static_cast<std::size_t>(mx)] = static_cast<std::int16_t>(d > mx ? 256 : d);
    }
    memo_key_.fill(0);
  }
  int operator()(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
    if (mx - mn < min_diff_[static_cast<std::size_t>(mx)]) return -1;
    const std::uint32_t key = (1u << 24) | (std::uint32_t{r} << 16) | (std::uint32_t{g} << 8) | b;
    const std::size_t slot = (key * 2654435761u) >> 20;  // 12 bits
    if (memo_key_[slot] != key) {
      memo_key_[slot] = key;
      memo_label_[slot] = static_cast<std::int8_t>(classify_band_pixel(r, g, b, cfg_));
    }
    return memo_label_[slot];
  }

 private:
  const BandDecoderConfig& cfg_;
  std::array<std::int16_t, 256> min_diff_{};
  std::array<std::uint32_t, 4096> memo_key_{};
  std::array<std::int8_t, 4096> memo_label_{};
};

struct Run {
  int label;
  int begin;  // first row
  int end;    // one past the last row
};

}  // namespace

int classify_band_pixel(std::uint8_t r, std::uint8_t g, std::uint8_t b, const BandDecoderConfig& cfg) {
  const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
  if (mx < cfg.min_brightness || mx == 0) return -1;
  if (static_cast<double>(mx - mn) / mx < cfg.min_saturation) return -1;
  const Chroma c = chroma_of(r, g, b);
  double best = 1e9, second = 1e9;
  int label = -1;
  for (int i = 0; i < 4; ++i) {
    const double d = dist(c, references()[static_cast<std::size_t>(i)]);
    if (d < best) {
      second = best;
      best = d;
      label = i;
    } else if (d < second) {
      second = d;
    }
  }
  if (best > cfg.max_color_distance || second - best < cfg.color_margin) return -1;
  return label;
}

BandReading decode_band_column(const Image& image, int x, double expected_height_px, const BandDecoderConfig& cfg) {
  BandReading out;
  out.column = x;
  if (x < 0 || x >= image.width) {
    out.reason = "column outside the image";
    return out;
  }
  // Runs of equal labels; short unclassified gaps inside a run or between runs are tolerated.
  std::vector<Run> runs;
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* p = image.at(x, y);
    const int l = classify_band_pixel(p[0], p[1], p[2], cfg);
    if (l < 0) continue;
    if (!runs.empty() && runs.back().label == l && y - runs.back().end <= cfg.max_gap_px)
      runs.back().end = y + 1;
    else
      runs.push_back({l, y, y + 1});
  }
  // Blocks: maximal sequences of runs separated by at most max_gap_px.
  std::vector<std::pair<std::size_t, std::size_t>> blocks;  // [first, last] run indices
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!blocks.empty() && runs[i].begin - runs[blocks.back().second].end <= cfg.max_gap_px)
      blocks.back().second = i;
    else
      blocks.push_back({i, i});
  }
  std::string why = blocks.empty() ? "no band pixels" : "";
  int best_block_h = -1;
  for (const auto& [first, last] : blocks) {
    const int top = runs[first].begin, bottom = runs[last].end;  // [top, bottom)
    const int h = bottom - top;
    if (h < 3 * cfg.min_band_px) {
      if (why.empty()) why = "bands too small";
      continue;
    }
    if (top == 0 || bottom == image.height) {
      why = "bands cut off by the image edge";
      continue;
    }
    if (expected_height_px > 0 && std::abs(h - expected_height_px) > cfg.height_tolerance * expected_height_px) {
      why = "band block height " + std::to_string(h) + " px, expected " +
            std::to_string(static_cast<int>(std::lround(expected_height_px)));
      continue;
    }
    // Each run (its extent including half of the gaps around it) must be a whole number of bands.
    const double unit = h / 3.0;
    std::vector<int> bands;
    bool consistent = true;
    for (std::size_t i = first; i <= last && consistent; ++i) {
      const double b = (i == first) ? top : 0.5 * (runs[i - 1].end + runs[i].begin);
      const double e = (i == last) ? bottom : 0.5 * (runs[i].end + runs[i + 1].begin);
      const double k = std::round((e - b) / unit);
      if (k < 1 || std::abs((e - b) - k * unit) > cfg.band_tolerance * unit ||
          (i > first && runs[i].label == runs[i - 1].label)) {
        consistent = false;
        break;
      }
      for (int j = 0; j < static_cast<int>(k); ++j) bands.push_back(runs[i].label);
    }
    if (!consistent || bands.size() != 3) {
      why = "band sizes are not consistent";
      continue;
    }
    const int id = fiducial_id_from_bands({bands[0], bands[1], bands[2]});
    if (out.ok && id != out.id) {
      // two valid blocks in one column that read differently: ambiguous
      out = BandReading{};
      out.column = x;
      out.reason = "two different band blocks";
      return out;
    }
    if (h <= best_block_h) continue;
    best_block_h = h;
    out.ok = true;
    out.bands = {bands[0], bands[1], bands[2]};
    out.id = id;
    out.top_row = top;
    out.bottom_row = bottom - 1;
    out.agreement = 1.0;
  }
  if (!out.ok) out.reason = why;
  return out;
}

std::vector<int> band_pixel_counts(const Image& image, const BandDecoderConfig& cfg) {
  std::vector<int> count(static_cast<std::size_t>(std::max(0, image.width)), 0);
  if (image.empty()) return count;
  PixelClassifier classify(cfg);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* p = image.at(0, y);
    for (int x = 0; x < image.width; ++x, p += 3)
      if (classify(p[0], p[1], p[2]) >= 0) ++count[static_cast<std::size_t>(x)];
  }
  return count;
}

BandReading decode_fiducial_bands(const Image& image, int near_x, double expected_height_px,
                                  const BandDecoderConfig& cfg) {
  BandReading out;
  if (image.empty()) {
    out.reason = "empty image";
    return out;
  }
  // Band pixels per column.
  const std::vector<int> count = band_pixel_counts(image, cfg);
  const int peak = *std::max_element(count.begin(), count.end());
  if (peak < 3 * cfg.min_band_px) {
    out.reason = "no beacon in view";
    return out;
  }
  // Runs of columns holding at least half the peak; take the one nearest near_x.
  int best_b = -1, best_e = -1, best_d = 1 << 30;
  for (int x = 0; x < image.width;) {
    if (count[static_cast<std::size_t>(x)] * 2 < peak) {
      ++x;
      continue;
    }
    int e = x;
    while (e < image.width && count[static_cast<std::size_t>(e)] * 2 >= peak) ++e;
    const int d = (near_x < x) ? x - near_x : (near_x >= e ? near_x - e + 1 : 0);
    if (d < best_d) {
      best_d = d;
      best_b = x;
      best_e = e;
    }
    x = e;
  }
  const int mid = (best_b + best_e - 1) / 2;
  const int half_span = std::max(0, (best_e - best_b) / 4);  // sample the middle half of the beacon
  const int n = std::max(1, cfg.columns);
  std::map<int, int> votes;
  int valid = 0;
  BandReading first_ok;
  std::string last_reason;
  for (int i = 0; i < n; ++i) {
    const int x = (n == 1) ? mid : mid - half_span + (2 * half_span * i) / (n - 1);
    const BandReading r = decode_band_column(image, x, expected_height_px, cfg);
    if (r.ok) {
      ++votes[r.id];
      ++valid;
      if (!first_ok.ok || std::abs(x - mid) < std::abs(first_ok.column - mid)) first_ok = r;
    } else {
      last_reason = r.reason;
    }
  }
  out.column = mid;
  if (votes.empty()) {
    out.reason = last_reason.empty() ? "no bands read" : last_reason;
    return out;
  }
  if (votes.size() > 1) {
    out.reason = "columns disagree";
    return out;
  }
  const double agreement = static_cast<double>(valid) / n;
  if (agreement < cfg.min_agreement) {
    out.reason = "too few columns read (" + last_reason + ")";
    out.agreement = agreement;
    return out;
  }
  out = first_ok;
  out.column = mid;
  out.agreement = agreement;
  // Use the first-found reading for the bands (all agree).
  out.id = votes.begin()->first;
  return out;
}

}  // namespace fuselab
