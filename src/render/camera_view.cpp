#include "render/camera_view.h"

#include <cmath>

#include "core/error.h"
#include "render/image.h"

namespace fuselab {

void CameraView::validate(const std::string& what) const {
  check_image_size(width, height, what);
  if (projection == Projection::kPerspective) {
    if (!(hfov_rad > 0.0 && hfov_rad < kPi))
      throw InputError(what, 0, "field of view " + std::to_string(rad_to_deg(hfov_rad)) +
                                    " deg is outside (0, 180) deg");
    if (!(near_m > 0.0 && far_m > near_m && std::isfinite(far_m)))
      throw InputError(what, 0, "clipping distances need 0 < near < far");
  } else {
    if (!(x_max_m > x_min_m && y_max_m > y_min_m && std::isfinite(x_max_m - x_min_m) && std::isfinite(y_max_m - y_min_m)))
      throw InputError(what, 0, "overhead rectangle is empty");
    if (!(z_top_m > z_bottom_m)) throw InputError(what, 0, "overhead view needs z_top > z_bottom");
  }
}

double CameraView::focal_px() const { return 0.5 * width / std::tan(0.5 * hfov_rad); }

double CameraView::vfov_rad() const { return 2.0 * std::atan(std::tan(0.5 * hfov_rad) * height / width); }

bool CameraView::project(const Eigen::Vector3d& p_W, Eigen::Vector2d& px) const {
  if (projection == Projection::kOrthographic) {
    px.x() = (p_W.x() - x_min_m) / (x_max_m - x_min_m) * width;
    px.y() = (y_max_m - p_W.y()) / (y_max_m - y_min_m) * height;
    return true;
  }
  const Eigen::Vector3d p_C = X_WC.inverse() * p_W;
  if (p_C.x() <= 0.0) return false;
  const double f = focal_px();
  px.x() = 0.5 * width - f * p_C.y() / p_C.x();
  px.y() = 0.5 * height - f * p_C.z() / p_C.x();
  return true;
}

CameraView CameraView::perspective(const Eigen::Isometry3d& X_WC, double hfov_rad, int width, int height) {
  CameraView v;
  v.X_WC = X_WC;
  v.hfov_rad = hfov_rad;
  v.width = width;
  v.height = height;
  return v;
}

CameraView CameraView::overhead(double x_min_m, double y_min_m, double x_max_m, double y_max_m, double px_per_m) {
  CameraView v;
  v.projection = Projection::kOrthographic;
  v.x_min_m = x_min_m;
  v.x_max_m = x_max_m;
  v.y_min_m = y_min_m;
  v.y_max_m = y_max_m;
  v.width = static_cast<int>(std::lround((x_max_m - x_min_m) * px_per_m));
  v.height = static_cast<int>(std::lround((y_max_m - y_min_m) * px_per_m));
  return v;
}

}  // namespace fuselab
