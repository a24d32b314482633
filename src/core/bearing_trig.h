#pragma once
/// \file The cosines and sines of a sensor's bearings, kept while the bearings stay the same.
#include <cmath>
#include <cstddef>
#include <vector>

namespace fuselab {

/// A laser's or a sonar ring's bearings are the same scan after scan, and std::cos and std::sin of
/// the same double give the same bits: so each cosine and sine is taken once, not once a scan.
class BearingTrig {
 public:
  /// Brings the table up to `bearing_rad`: a comparison while the list is the one seen last.
  void update(const std::vector<double>& bearing_rad) {
    if (bearing_rad == bearing_rad_) return;
    bearing_rad_ = bearing_rad;
    cos_.resize(bearing_rad_.size());
    sin_.resize(bearing_rad_.size());
    for (std::size_t i = 0; i < bearing_rad_.size(); ++i) cos_[i] = std::cos(bearing_rad_[i]), sin_[i] = std::sin(bearing_rad_[i]);
  }
  std::size_t size() const { return cos_.size(); }
  double cos(std::size_t i) const { return cos_[i]; }
  double sin(std::size_t i) const { return sin_[i]; }

 private:
  std::vector<double> bearing_rad_, cos_, sin_;
};

}  // namespace fuselab
