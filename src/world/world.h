#pragma once
/// \file The Bullet world: the static and dynamic bodies of a WorldDesc, the ground, and one fixed
/// step. Every collision object carries a SurfaceTable (user pointer) telling sensors what they hit.
#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolverInterface.h>

#include <functional>
#include <memory>
#include <vector>

#include "world/world_desc.h"

namespace fuselab {

/// Collision filter groups. Sensor rays use kRayMask: they see walls and movable bodies, never the
/// floor (a plane every ray would test, docs/toolchain.md, trap 5) and never the robot's own links. A ray
/// callback must set m_collisionFilterGroup = kGroupRobot (static objects only collide with dynamic
/// bodies and the robot) and m_collisionFilterMask = kRayMask.
enum CollisionGroup : int {
  kGroupStatic = 1 << 0,
  kGroupDynamic = 1 << 1,
  kGroupFloor = 1 << 2,
  kGroupRobot = 1 << 3,
};
inline constexpr int kRayMask = kGroupStatic | kGroupDynamic;

/// What a sensor learns from hitting a surface.
struct SurfaceInfo {
  double laser_retro = 0.0;  ///< reported laser intensity
  int fiducial_id = -1;      ///< fiducial id of the model, -1 if none
  int model_index = -1;      ///< index into WorldDesc::models, -1 for the robot and the ground
  double friction = -1.0;    ///< Coulomb friction of this part; < 0: the collision object's own
};

/// Per collision object: one SurfaceInfo per compound child (or one for a plain shape).
struct SurfaceTable {
  std::vector<SurfaceInfo> parts;
  const SurfaceInfo& part(int child) const {
    return parts[(child >= 0 && static_cast<std::size_t>(child) < parts.size()) ? static_cast<std::size_t>(child) : 0];
  }
};

/// Physics settings (unit comments on every number).
struct WorldConfig {
  double gravity_mps2 = 9.81;          ///< (unit: m/s²)
  int solver_iterations = 10;          ///< sequential-impulse iterations per step
  double ground_friction = 0.9;        ///< ground Coulomb friction coefficient
  bool add_ground = true;              ///< add a ground plane z = 0 when the world has none
  /// The constraint solver. kDantzig solves each island's joints and contacts exactly as a mixed LCP
  /// (Bullet's btMLCPSolver + btDantzigSolver, falling back to sequential impulses when it fails).
  /// The robot's 0.5 kg wheels on a 13 kg chassis are a mass ratio that sequential impulses do not
  /// converge on in 10 iterations at dt 0.01 s: measured, an arc of radius 1 m came out 1.044 m and a
  /// parked robot crept 9 mm in 3 s; with kDantzig 0.994 m and 0 mm (docs/robot.md).
  enum class Solver { kDantzig, kSequentialImpulse };
  Solver solver = Solver::kDantzig;
  /// Constraint force mixing (Bullet's m_globalCfm; unit: s/kg): cfm/dt is added to the diagonal of
  /// every island's LCP matrix (and softens sequential-impulse rows the same way). With 0 the matrix
  /// is singular whenever a wheel's manifold holds two points (redundant rows): measured, the Dantzig
  /// solve then failed on 13 % of steps of the drive tests and 21 % of a corridor drive, each failure
  /// falling back to 10 sequential-impulse iterations (a parked robot crept 5.4 cm in 30 s at dt 0.02 s, the step then).
  /// 1e-6 removes every failure; under the robot's 130 N weight it lets a contact give 0.13 mm/s
  /// before the position correction, and a parked robot sinks 0.01 mm.
  double global_cfm = 1e-6;
  /// Sequential impulses only: solve in a (deterministic) shuffled order, so the first wheel in the
  /// list is not favoured (in a fixed order a straight drive yawed 2.5° in 5 s).
  bool randomize_solver_order = true;
  bool two_friction_directions = true;  ///< both tangent directions per contact
  /// Elements in each of Bullet's pools of contact manifolds and collision algorithms. Past a pool's
  /// end Bullet allocates from the heap, so the size changes where the memory comes from, not a
  /// result. Bullet's default, 4096, is about 4 MB of memory zeroed for every World, and `paper`
  /// builds thousands; a robot among a few hundred static bodies touches far fewer than 512 pairs.
  int collision_pool_size = 512;
};

/// One body built from the description.
struct WorldBody {
  btCollisionObject* object = nullptr;  ///< owned by World
  btRigidBody* rigid = nullptr;         ///< same object when it is a rigid body
  int model_index = -1;
  int link_index = -1;
  bool is_static = true;
};

class World {
 public:
  /// `desc` must satisfy check_world_desc (world_check.h): the loader and the codec check every desc
  /// they build; one built by hand is the caller's to check.
  explicit World(const WorldDesc& desc, const WorldConfig& config = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  btDiscreteDynamicsWorld& bullet() { return *dynamics_; }
  const btDiscreteDynamicsWorld& bullet() const { return *dynamics_; }
  const WorldDesc& desc() const { return desc_; }
  const WorldConfig& config() const { return config_; }
  const std::vector<WorldBody>& bodies() const { return bodies_; }
  /// The world's bounds (the models' box grown by 5 m, docs/architecture.md).
  const Aabb& bounds() const { return bounds_; }

  /// One physics step of exactly dt (stepSimulation(dt, 0): no internal sub-stepping, no clock).
  void step(double dt_s);
  /// Dantzig solves that failed and fell back to sequential impulses since construction (0 for the
  /// sequential-impulse solver).
  int solver_fallbacks() const;
  /// Simulated time since construction (unit: seconds).
  double time_s() const { return time_s_; }
  /// Incremented whenever a body is added, removed, or a static body moved; sensors' caches key on it.
  std::uint64_t structure_version() const { return structure_version_; }
  void bump_structure_version() { ++structure_version_; }

  /// Called by Bullet before each internal tick (actuators hook in here).
  void set_pre_tick(std::function<void(double dt_s)> f) { pre_tick_ = std::move(f); }

  /// Surface of a collision object and child part (never null for objects of this world or a robot).
  static const SurfaceInfo& surface(const btCollisionObject* object, int child_index);

  /// Adopts a shape/body/constraint so that it lives as long as the world (used by robot builders).
  void own(std::unique_ptr<btCollisionShape> s) { shapes_.push_back(std::move(s)); }
  void own(std::unique_ptr<btCollisionObject> o) { objects_.push_back(std::move(o)); }
  void own(std::unique_ptr<btTypedConstraint> c) { constraints_.push_back(std::move(c)); }
  void own(std::unique_ptr<btMotionState> m) { motion_states_.push_back(std::move(m)); }
  void own(std::unique_ptr<SurfaceTable> t) { surfaces_.push_back(std::move(t)); }
  void own(std::unique_ptr<btStridingMeshInterface> m) { meshes_.push_back(std::move(m)); }

  /// Builds a Bullet shape for one geometry (meshes: a BVH triangle mesh when static, else a
  /// convex hull). The shape is owned by the world.
  btCollisionShape* make_shape(const Geometry& g, bool is_static);

 private:
  static void tick_callback(btDynamicsWorld* w, btScalar dt);
  void build();

  WorldDesc desc_;
  WorldConfig config_;
  Aabb bounds_;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMLCPSolverInterface> mlcp_;
  std::unique_ptr<btConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> dynamics_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btStridingMeshInterface>> meshes_;
  std::vector<std::unique_ptr<btMotionState>> motion_states_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints_;
  std::vector<std::unique_ptr<SurfaceTable>> surfaces_;
  std::vector<WorldBody> bodies_;
  std::function<void(double)> pre_tick_;
  double time_s_ = 0.0;
  double step_origin_s_ = 0.0, step_dt_s_ = 0.0;
  std::uint64_t step_count_ = 0;
  std::uint64_t structure_version_ = 0;
};

/// Eigen ↔ Bullet conversions.
btTransform to_bt(const Eigen::Isometry3d& X);
Eigen::Isometry3d from_bt(const btTransform& X);
inline btVector3 to_bt(const Eigen::Vector3d& v) { return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())}; }
inline Eigen::Vector3d from_bt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace fuselab
