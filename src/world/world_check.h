#pragma once
/// \file The invariants of a WorldDesc, checked in one place. Everything that builds a WorldDesc from
/// outside data (the SDF loader, the world codec) calls check_world_desc before handing it on, and
/// World (world.h) may assume a desc that passed it: every number is finite and within the range
/// Bullet's single-precision floats keep meaningful, every rotation is a rotation.
#include <functional>
#include <string>

#include "world/world_desc.h"

namespace fuselab {

/// Where in a WorldDesc a checked value is: which part, by index, and which of its fields.
struct DescPlace {
  enum class Part { kWorld, kModel, kLink, kCollision, kVisual };
  enum class Field {
    kPose,          ///< X_WM, X_ML, X_LC or X_LV
    kGeometry,      ///< the geometry as a whole (its type)
    kBoxSize,
    kCylinderRadius,
    kCylinderLength,
    kSphereRadius,
    kPlaneNormal,
    kPlaneSize,
    kMeshScale,
    kMeshPath,
    kLaserRetro,
    kFriction,
    kColor,
    kMass,
    kInertia,
    kInertialPose,  ///< X_LI
    kFiducialId,
  };
  Part part = Part::kWorld;
  int model = -1;  ///< index into WorldDesc::models
  int link = -1;   ///< index into ModelDesc::links
  int index = -1;  ///< index into LinkDesc::collisions or LinkDesc::visuals
  Field field = Field::kPose;
  bool operator<(const DescPlace& o) const;
};

/// The line of a place in the desc's file (0 when unknown), for the error's FILE:LINE.
using DescLineOf = std::function<int(const DescPlace&)>;

/// Limits (unit: metres, kg, kg m²). Lengths are sizes, radii and every pose's translation.
inline constexpr double kMinLengthM = 1e-6;
inline constexpr double kMaxLengthM = 1e4;
inline constexpr double kMinMeshScale = 1e-6;
inline constexpr double kMaxMeshScale = 1e6;
inline constexpr double kMinMassKg = 1e-6;
inline constexpr double kMaxMassKg = 1e6;
inline constexpr double kMaxInertiaKgM2 = 1e15;
inline constexpr double kMaxSurfaceValue = 1e9;  ///< laser_retro and friction

/// Checks every invariant of `w` and throws InputError(w.file, line, message) at the first value that
/// breaks one, in model → link → collision → visual order; the message names the model, link,
/// collision or visual and the field (`model 'wall' link 'l' collision 'c': box size must be …`).
/// The line is line_of(place) when given, else the model's source_line (0 outside a model).
///
/// Checked: every pose finite, its rotation orthonormal with determinant +1, its translation within
/// ±kMaxLengthM; box sizes, cylinder radii and lengths, sphere radii positive, finite and within
/// [kMinLengthM, kMaxLengthM]; plane normals finite unit vectors, plane sizes positive and finite,
/// planes only in static models; mesh scales positive, finite, within [kMinMeshScale, kMaxMeshScale],
/// mesh paths not empty; laser_retro and friction finite, ≥ 0 and ≤ kMaxSurfaceValue; colours in
/// [0, 1]; for non-static models a mass within [kMinMassKg, kMaxMassKg], finite principal moments in
/// [0, kMaxInertiaKgM2] and a valid inertial pose; fiducial ids in 0..63 and not used twice.
void check_world_desc(const WorldDesc& w, const DescLineOf& line_of = {});

}  // namespace fuselab
