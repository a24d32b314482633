#include "world/world.h"

#include <BulletCollision/CollisionShapes/btBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>

#include "world/mesh.h"
#include "world/mlcp_solver.h"

#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>

#include <algorithm>
#include <cmath>

namespace fuselab {

btTransform to_bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  const Eigen::Vector3d t = X.translation();
  btMatrix3x3 b(btScalar(R(0, 0)), btScalar(R(0, 1)), btScalar(R(0, 2)), btScalar(R(1, 0)), btScalar(R(1, 1)),
                btScalar(R(1, 2)), btScalar(R(2, 0)), btScalar(R(2, 1)), btScalar(R(2, 2)));
  return btTransform(b, to_bt(t));
}

Eigen::Isometry3d from_bt(const btTransform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = X.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = b[r][c];
  out.translation() = from_bt(X.getOrigin());
  return out;
}

namespace {
const SurfaceInfo kNoSurface{};

// Per-part friction (a compound's children may differ: a robot's frictionless caster on its chassis).
// Bullet combines two frictions as their product; a part with its own friction replaces its object's.
double part_friction(const btCollisionObjectWrapper* w, int index) {
  const SurfaceInfo& s = World::surface(w->getCollisionObject(), index);
  return s.friction >= 0 ? s.friction : static_cast<double>(w->getCollisionObject()->getFriction());
}

bool contact_added(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int index0,
                   const btCollisionObjectWrapper* w1, int, int index1) {
  cp.m_combinedFriction = btScalar(std::min(10.0, part_friction(w0, index0) * part_friction(w1, index1)));
  return true;
}
}  // namespace

const SurfaceInfo& World::surface(const btCollisionObject* object, int child_index) {
  if (!object) return kNoSurface;
  const auto* table = static_cast<const SurfaceTable*>(object->getUserPointer());
  if (!table || table->parts.empty()) return kNoSurface;
  return table->part(child_index);
}

World::World(const WorldDesc& desc, const WorldConfig& config) : desc_(desc), config_(config) {
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = config_.collision_pool_size;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = config_.collision_pool_size;
  collision_config_ = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  if (config_.solver == WorldConfig::Solver::kDantzig) {
    mlcp_ = std::make_unique<btDantzigSolver>();
    solver_ = std::make_unique<MlcpSolver>(mlcp_.get());
  } else {
    solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  }
  dynamics_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                        collision_config_.get());
  dynamics_->setGravity(btVector3(0, 0, btScalar(-config_.gravity_mps2)));
  dynamics_->getSolverInfo().m_numIterations = config_.solver_iterations;
  dynamics_->getSolverInfo().m_globalCfm = btScalar(config_.global_cfm);
  if (config_.solver == WorldConfig::Solver::kDantzig) {
    dynamics_->getSolverInfo().m_minimumSolverBatchSize = 1;  // one small matrix per island
  } else if (config_.randomize_solver_order) {
    dynamics_->getSolverInfo().m_solverMode |= SOLVER_RANDMIZE_ORDER;
  }
  if (config_.two_friction_directions) dynamics_->getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  dynamics_->setInternalTickCallback(&World::tick_callback, this, true);
  // Bullet's contact-added hook is one process-wide function pointer; every World sets the same one.
  gContactAddedCallback = &contact_added;
  bounds_ = desc_.bounds(5.0);
  build();
}

World::~World() {
  // Constraints first, then bodies, then shapes (the unique_ptrs' order does the rest).
  for (auto& c : constraints_) dynamics_->removeConstraint(c.get());
  for (int i = dynamics_->getNumCollisionObjects() - 1; i >= 0; --i) {
    btCollisionObject* o = dynamics_->getCollisionObjectArray()[i];
    if (auto* rb = btRigidBody::upcast(o)) dynamics_->removeRigidBody(rb);
    else dynamics_->removeCollisionObject(o);
  }
}

int World::solver_fallbacks() const {
  if (config_.solver != WorldConfig::Solver::kDantzig) return 0;
  return static_cast<const MlcpSolver*>(solver_.get())->getNumFallbacks();
}

void World::tick_callback(btDynamicsWorld* w, btScalar dt) {
  auto* self = static_cast<World*>(w->getWorldUserInfo());
  if (self->pre_tick_) self->pre_tick_(static_cast<double>(dt));
}

void World::step(double dt_s) {
  dynamics_->stepSimulation(btScalar(dt_s), 0, btScalar(dt_s));
  // time as a whole number of steps, not a running sum (0.1 + 0.1 + … drifts off the tick grid)
  if (dt_s != step_dt_s_) {
    step_origin_s_ = time_s_;
    step_count_ = 0;
    step_dt_s_ = dt_s;
  }
  ++step_count_;
  const double rate = std::round(1.0 / dt_s);  // steps per second, when dt divides a second
  time_s_ = step_origin_s_ + (std::abs(rate * dt_s - 1.0) < 1e-12 ? static_cast<double>(step_count_) / rate
                                                                   : static_cast<double>(step_count_) * dt_s);
}

btCollisionShape* World::make_shape(const Geometry& g, bool is_static) {
  std::unique_ptr<btCollisionShape> shape;
  switch (g.type) {
    case GeometryType::kBox:
      shape = std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(g.box_size / 2)));
      break;
    case GeometryType::kCylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(btScalar(g.radius), btScalar(g.radius), btScalar(g.length / 2)));
      break;
    case GeometryType::kSphere:
      shape = std::make_unique<btSphereShape>(btScalar(g.radius));
      break;
    case GeometryType::kPlane: {
      const Eigen::Vector3d n = g.plane_normal.normalized();
      shape = std::make_unique<btStaticPlaneShape>(to_bt(n), btScalar(0));
      break;
    }
    case GeometryType::kMesh: {
      const auto mesh = load_mesh(g.mesh_path);
      if (is_static) {
        auto arr = std::make_unique<btTriangleMesh>(true, false);
        for (std::size_t i = 0; i + 2 < mesh->indices.size(); i += 3) {
          btVector3 v[3];
          for (int k = 0; k < 3; ++k) {
            const Eigen::Vector3f& p = mesh->vertices[mesh->indices[i + k]];
            v[k] = btVector3(btScalar(p.x() * g.mesh_scale.x()), btScalar(p.y() * g.mesh_scale.y()),
                             btScalar(p.z() * g.mesh_scale.z()));
          }
          arr->addTriangle(v[0], v[1], v[2]);
        }
        shape = std::make_unique<btBvhTriangleMeshShape>(arr.get(), true);
        meshes_.push_back(std::move(arr));
      } else {
        auto hull = std::make_unique<btConvexHullShape>();
        for (const auto& p : mesh->vertices)
          hull->addPoint(btVector3(btScalar(p.x() * g.mesh_scale.x()), btScalar(p.y() * g.mesh_scale.y()),
                                   btScalar(p.z() * g.mesh_scale.z())),
                         false);
        hull->recalcLocalAabb();
        hull->optimizeConvexHull();
        shape = std::move(hull);
      }
      break;
    }
  }
  shape->setMargin(g.type == GeometryType::kMesh && !is_static ? btScalar(0.001) : shape->getMargin());
  btCollisionShape* raw = shape.get();
  shapes_.push_back(std::move(shape));
  return raw;
}

void World::build() {
  bool has_ground = false;
  for (std::size_t mi = 0; mi < desc_.models.size(); ++mi) {
    const ModelDesc& model = desc_.models[mi];
    if (model.is_ground()) has_ground = true;
    for (std::size_t li = 0; li < model.links.size(); ++li) {
      const LinkDesc& link = model.links[li];
      if (link.collisions.empty()) continue;
      auto table = std::make_unique<SurfaceTable>();
      const Eigen::Isometry3d X_WL = model.X_WM * link.X_ML;
      const bool ground = model.is_ground();
      // Static: the link frame is the body frame. Dynamic: the body frame is the inertial frame.
      const Eigen::Isometry3d X_LB = model.is_static ? Eigen::Isometry3d::Identity() : link.X_LI;
      btCollisionShape* shape = nullptr;
      double friction = link.collisions.front().friction;
      const bool single = link.collisions.size() == 1 && (link.collisions[0].X_LC.matrix() - X_LB.matrix()).norm() < 1e-15;
      if (single) {
        shape = make_shape(link.collisions[0].geometry, model.is_static);
      } else {
        auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(link.collisions.size()));
        for (const auto& c : link.collisions)
          compound->addChildShape(to_bt(X_LB.inverse() * c.X_LC), make_shape(c.geometry, model.is_static));
        shape = compound.get();
        shapes_.push_back(std::move(compound));
      }
      for (const auto& c : link.collisions) {
        SurfaceInfo s;
        s.laser_retro = c.laser_retro;
        s.fiducial_id = model.fiducial_id ? *model.fiducial_id : -1;
        s.model_index = ground ? -1 : static_cast<int>(mi);
        table->parts.push_back(s);
      }
      const btTransform X_WB = to_bt(X_WL * X_LB);
      WorldBody body;
      body.model_index = static_cast<int>(mi);
      body.link_index = static_cast<int>(li);
      body.is_static = model.is_static;
      const int group = ground ? kGroupFloor : (model.is_static ? kGroupStatic : kGroupDynamic);
      const int mask = model.is_static ? (kGroupDynamic | kGroupRobot) : (kGroupStatic | kGroupDynamic | kGroupFloor | kGroupRobot);
      if (model.is_static) {
        auto obj = std::make_unique<btCollisionObject>();
        obj->setCollisionShape(shape);
        obj->setWorldTransform(X_WB);
        obj->setFriction(btScalar(ground ? config_.ground_friction : friction));
        obj->setRollingFriction(0);
        obj->setUserPointer(table.get());
        dynamics_->addCollisionObject(obj.get(), group, mask);
        body.object = obj.get();
        objects_.push_back(std::move(obj));
      } else {
        btVector3 inertia = to_bt(link.inertia_diag);
        const btScalar mass = btScalar(link.mass_kg);
        if (inertia.length2() == 0 && mass > 0) shape->calculateLocalInertia(mass, inertia);
        auto ms = std::make_unique<btDefaultMotionState>(X_WB);
        btRigidBody::btRigidBodyConstructionInfo info(mass, ms.get(), shape, inertia);
        info.m_friction = btScalar(friction);
        auto rb = std::make_unique<btRigidBody>(info);
        rb->setUserPointer(table.get());
        dynamics_->addRigidBody(rb.get(), group, mask);
        body.object = rb.get();
        body.rigid = rb.get();
        motion_states_.push_back(std::move(ms));
        objects_.push_back(std::move(rb));
      }
      bodies_.push_back(body);
      surfaces_.push_back(std::move(table));
    }
  }
  if (!has_ground && config_.add_ground) {
    auto shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), btScalar(0));
    auto table = std::make_unique<SurfaceTable>();
    table->parts.push_back(SurfaceInfo{});
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    obj->setFriction(btScalar(config_.ground_friction));
    obj->setUserPointer(table.get());
    dynamics_->addCollisionObject(obj.get(), kGroupFloor, kGroupDynamic | kGroupRobot);
    objects_.push_back(std::move(obj));
    shapes_.push_back(std::move(shape));
    surfaces_.push_back(std::move(table));
  }
}

}  // namespace fuselab
