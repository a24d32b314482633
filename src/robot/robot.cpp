#include "robot/robot.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace fuselab {
namespace {

// A rotation taking z onto `axis` (for hinge frames) and x onto `axis` (for slider frames).
Eigen::Matrix3d rotation_z_to(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
}
Eigen::Matrix3d rotation_x_to(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), axis).toRotationMatrix();
}

}  // namespace

Eigen::Isometry3d Robot::joint_motion(int joint, double q) const {
  const RobotJoint& j = model_.joints[static_cast<std::size_t>(joint)];
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (j.type == JointType::kPrismatic) M.translation() = j.axis * q;
  else if (j.type != JointType::kFixed) M.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  return M;
}

Robot::Robot(World& world, const RobotModel& model, const RobotBuildOptions& options) : world_(world), model_(model) {
  const std::size_t nl = model_.links.size(), nj = model_.joints.size();
  kinematic_.assign(nj, 0);
  kinematic_q_.assign(nj, 0.0);
  for (const auto& name : options.kinematic_joints) {
    const int j = model_.joint_index(name);
    if (j < 0) throw InputError(model_.file, 0, "kinematic joint '" + name + "' is not a joint of the robot");
    kinematic_[static_cast<std::size_t>(j)] = 1;
  }
  // A kinematic joint moves only the links that ride on its child without further simulated joints:
  // a body below it would keep the joint frames of the zero position.
  for (std::size_t ji = 0; ji < nj; ++ji) {
    if (!kinematic_[ji]) continue;
    std::vector<int> stack{model_.joints[ji].child};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      for (std::size_t k = 0; k < nj; ++k) {
        const RobotJoint& jk = model_.joints[k];
        if (jk.parent != l) continue;
        if (jk.type != JointType::kFixed && !kinematic_[k])
          throw InputError(model_.file, jk.line, "kinematic joint '" + model_.joints[ji].name + "' has the simulated joint '" +
                                                     jk.name + "' below it: make it kinematic too, or '" +
                                                     model_.joints[ji].name + "' simulated");
        stack.push_back(jk.child);
      }
    }
  }
  // Group links: a child joins its parent's body across fixed and kinematic joints, and also when it
  // has no mass and no geometry of its own (a frame like a sensor mount).
  link_group_root_.assign(nl, -1);
  std::vector<int> order;  // links from the root down
  order.push_back(model_.root);
  link_group_root_[static_cast<std::size_t>(model_.root)] = model_.root;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int parent = order[k];
    for (std::size_t ji = 0; ji < nj; ++ji) {
      const RobotJoint& j = model_.joints[ji];
      if (j.parent != parent) continue;
      const RobotLink& child = model_.links[static_cast<std::size_t>(j.child)];
      const bool massless = child.mass_kg == 0.0;
      const bool merge = j.type == JointType::kFixed || kinematic_[ji] || massless;
      if (massless && !(j.type == JointType::kFixed || kinematic_[ji]) && !child.collisions.empty())
        throw InputError(model_.file, child.line, "link '" + child.name + "' moves on joint '" + j.name +
                                                      "' and has collision geometry but no <inertial> mass");
      link_group_root_[static_cast<std::size_t>(j.child)] =
          merge ? link_group_root_[static_cast<std::size_t>(parent)] : j.child;
      order.push_back(j.child);
    }
  }
  // Bodies: mass, centre of mass, inertia about it, principal axes; compound of the group's collisions.
  link_body_.assign(nl, -1);
  std::vector<int> group_roots;
  for (int l : order)
    if (link_group_root_[static_cast<std::size_t>(l)] == l) group_roots.push_back(l);
  const Eigen::Isometry3d X_W_root = options.X_W_root;
  for (int g : group_roots) {
    const int body_index = static_cast<int>(bodies_.size());
    double m = 0.0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    std::vector<int> members;
    for (int l : order)
      if (link_group_root_[static_cast<std::size_t>(l)] == g) {
        members.push_back(l);
        link_body_[static_cast<std::size_t>(l)] = body_index;
      }
    // X_group_link at q = 0 (kinematic joints start at 0)
    auto X_g = [&](int l) { return model_.X_root_link(g).inverse() * model_.X_root_link(l); };
    for (int l : members) {
      const RobotLink& L = model_.links[static_cast<std::size_t>(l)];
      if (L.mass_kg <= 0) continue;
      m += L.mass_kg;
      c += L.mass_kg * (X_g(l) * L.X_LI).translation();
    }
    if (m <= 0) {
      const RobotLink& L = model_.links[static_cast<std::size_t>(g)];
      throw InputError(model_.file, L.line, "link '" + L.name + "' and the links fixed to it have no mass: a simulated body needs an <inertial>");
    }
    c /= m;
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (int l : members) {
      const RobotLink& L = model_.links[static_cast<std::size_t>(l)];
      if (L.mass_kg <= 0) continue;
      const Eigen::Isometry3d X_gI = X_g(l) * L.X_LI;
      const Eigen::Matrix3d R = X_gI.linear();
      const Eigen::Vector3d r = X_gI.translation() - c;
      I += R * L.inertia * R.transpose() + L.mass_kg * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    }
    // gear-motor armature of the joint that moves this group, about its axis
    if (const int pj = model_.parent_joint(g); pj >= 0)
      for (const auto& [name, a] : options.joint_armature)
        if (name == model_.joints[static_cast<std::size_t>(pj)].name) {
          const Eigen::Vector3d axis = model_.joints[static_cast<std::size_t>(pj)].axis;  // child frame = joint frame
          I += a * axis * axis.transpose();
        }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    Eigen::Matrix3d axes = es.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
    Eigen::Isometry3d X_gB = Eigen::Isometry3d::Identity();  // body (CoM, principal) frame in group root frame
    X_gB.linear() = axes;
    X_gB.translation() = c;
    const Eigen::Isometry3d X_Bg = X_gB.inverse();
    X_body_root_.push_back(X_Bg);

    auto compound = std::make_unique<btCompoundShape>(true);
    bool rolling_wheel = false;
    auto table = std::make_unique<SurfaceTable>();
    const double mu = options.friction;
    for (int l : members) {
      const RobotLink& L = model_.links[static_cast<std::size_t>(l)];
      double part_mu = -1.0;
      for (const auto& [name, f] : options.link_friction)
        if (name == L.name) part_mu = f;
      // A cylinder that rolls on its rim (its axis along the joint that turns it) gets a rounded tread:
      // Bullet's margin rounds its edges, so it touches the ground at its mid-plane as a tyre does. A flat
      // tread's contact jumps between the two edges, which changes the effective track by ± the width.
      const int lj = model_.parent_joint(l);
      const bool rolls = lj >= 0 && link_group_root_[static_cast<std::size_t>(l)] == l &&
                         model_.joints[static_cast<std::size_t>(lj)].type == JointType::kContinuous;
      for (const auto& col : L.collisions) {
        btCollisionShape* child_shape = world_.make_shape(col.geometry, false);
        if (rolls && col.geometry.type == GeometryType::kCylinder) {
          const Eigen::Vector3d cyl_axis = col.X_LC.linear().col(2);
          if (std::abs(cyl_axis.dot(model_.joints[static_cast<std::size_t>(lj)].axis)) > 0.999) {
            child_shape->setMargin(btScalar(std::min(col.geometry.radius, col.geometry.length / 2)));
            rolling_wheel = true;
          }
        }
        compound->addChildShape(to_bt(X_Bg * X_g(l) * col.X_LC), child_shape);
        SurfaceInfo part;
        part.friction = part_mu;
        table->parts.push_back(part);
      }
    }
    if (table->parts.empty()) table->parts.push_back(SurfaceInfo{});
    btCollisionShape* shape = compound.get();
    world_.own(std::move(compound));
    const Eigen::Vector3d moments = es.eigenvalues().cwiseMax(1e-9);
    const btTransform X_WB = to_bt(X_W_root * model_.X_root_link(g) * X_gB);
    auto ms = std::make_unique<btDefaultMotionState>(X_WB);
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(m), ms.get(), shape, to_bt(moments));
    info.m_friction = btScalar(mu);
    auto rb = std::make_unique<btRigidBody>(info);
    // a wheel's freshest contact point is its lowest; the older ones it rolled up off the ground only add rows
    if (rolling_wheel) rb->setContactProcessingThreshold(btScalar(options.wheel_contact_threshold_m));
    rb->setActivationState(DISABLE_DEACTIVATION);  // sleeping bodies ignore motors (docs/toolchain.md, trap 11)
    rb->setUserPointer(table.get());
    rb->setCollisionFlags(rb->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    world_.bullet().addRigidBody(rb.get(), kGroupRobot, kGroupStatic | kGroupDynamic | kGroupFloor);
    bodies_.push_back(rb.get());
    world_.own(std::move(ms));
    world_.own(std::move(rb));
    world_.own(std::move(table));
    mass_kg_ += m;
  }
  world_.bump_structure_version();
  // Constraints for the simulated joints.
  joint_constraints_.assign(nj, nullptr);
  joint_axis_child_.assign(nj, Eigen::Vector3d::UnitX());
  for (std::size_t ji = 0; ji < nj; ++ji) {
    const RobotJoint& j = model_.joints[ji];
    joint_axis_child_[ji] = j.axis;
    const int bp = link_body_[static_cast<std::size_t>(j.parent)], bc = link_body_[static_cast<std::size_t>(j.child)];
    if (bp == bc) continue;
    const int gp = link_group_root_[static_cast<std::size_t>(j.parent)];
    // joint frame in the parent body, child link frame (= joint frame at q = 0) in the child body
    const Eigen::Isometry3d X_Pb_J = X_body_root_[static_cast<std::size_t>(bp)] * model_.X_root_link(gp).inverse() *
                                     model_.X_root_link(j.parent) * j.X_PJ;
    const Eigen::Isometry3d X_Cb_J = X_body_root_[static_cast<std::size_t>(bc)];
    btRigidBody* parent = bodies_[static_cast<std::size_t>(bp)];
    btRigidBody* child = bodies_[static_cast<std::size_t>(bc)];
    std::unique_ptr<btTypedConstraint> c;
    if (j.type == JointType::kPrismatic) {
      Eigen::Isometry3d A = X_Cb_J, B = X_Pb_J;
      A.linear() = A.linear() * rotation_x_to(j.axis);
      B.linear() = B.linear() * rotation_x_to(j.axis);
      // A = parent, B = child: the slider's position is B's along A's x axis, the URDF's sign
      auto s = std::make_unique<btSliderConstraint>(*parent, *child, to_bt(B), to_bt(A), true);
      s->setLowerLinLimit(btScalar(j.lower));
      s->setUpperLinLimit(btScalar(j.upper));
      s->setLowerAngLimit(0);
      s->setUpperAngLimit(0);
      c = std::move(s);
    } else {
      Eigen::Isometry3d A = X_Cb_J, B = X_Pb_J;
      A.linear() = A.linear() * rotation_z_to(j.axis);
      B.linear() = B.linear() * rotation_z_to(j.axis);
      // A = child: Bullet's hinge motor drives body A relative to body B (docs/toolchain.md, trap 4)
      auto h = std::make_unique<btHingeConstraint>(*child, *parent, to_bt(A), to_bt(B), false);
      if (j.type == JointType::kRevolute) h->setLimit(btScalar(j.lower), btScalar(j.upper));
      c = std::move(h);
    }
    world_.bullet().addConstraint(c.get(), true);  // no collisions between jointed bodies
    joint_constraints_[ji] = c.get();
    world_.own(std::move(c));
  }
}

Robot::~Robot() = default;

bool Robot::is_kinematic(int joint) const { return kinematic_[static_cast<std::size_t>(joint)] != 0; }

Eigen::Isometry3d Robot::X_group_link(int link) const {
  const int g = link_group_root_[static_cast<std::size_t>(link)];
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int l = link; l != g;) {
    const int j = model_.parent_joint(l);
    const RobotJoint& J = model_.joints[static_cast<std::size_t>(j)];
    X = J.X_PJ * joint_motion(j, kinematic_q_[static_cast<std::size_t>(j)]) * X;
    l = J.parent;
  }
  return X;
}

Eigen::Isometry3d Robot::link_pose(int link) const {
  const int b = link_body_[static_cast<std::size_t>(link)];
  const btTransform& X_WB = bodies_[static_cast<std::size_t>(b)]->getWorldTransform();
  return from_bt(X_WB) * X_body_root_[static_cast<std::size_t>(b)] * X_group_link(link);
}

Eigen::Isometry3d Robot::link_pose(const std::string& name) const {
  const int l = model_.link_index(name);
  if (l < 0) throw InputError(model_.file, 0, "the robot has no link '" + name + "'");
  return link_pose(l);
}

Eigen::Vector3d Robot::root_linear_velocity() const {
  const btRigidBody* b = body_of_link(model_.root);
  const Eigen::Vector3d p = root_pose().translation();
  return from_bt(b->getVelocityInLocalPoint(to_bt(Eigen::Vector3d(p - from_bt(b->getCenterOfMassPosition())))));
}

Eigen::Vector3d Robot::root_angular_velocity() const { return from_bt(body_of_link(model_.root)->getAngularVelocity()); }

double Robot::joint_velocity(int joint) const {
  const RobotJoint& j = model_.joints[static_cast<std::size_t>(joint)];
  if (kinematic_[static_cast<std::size_t>(joint)] || !joint_constraints_[static_cast<std::size_t>(joint)]) return 0.0;
  const btRigidBody* p = body_of_link(j.parent);
  const btRigidBody* c = body_of_link(j.child);
  const Eigen::Vector3d axis_W = link_pose(j.child).linear() * j.axis;
  if (j.type == JointType::kPrismatic)
    return axis_W.dot(from_bt(c->getLinearVelocity()) - from_bt(p->getLinearVelocity()));
  return axis_W.dot(from_bt(c->getAngularVelocity()) - from_bt(p->getAngularVelocity()));
}

double Robot::joint_position(int joint) const {
  const auto ji = static_cast<std::size_t>(joint);
  if (kinematic_[ji]) return kinematic_q_[ji];
  btTypedConstraint* c = joint_constraints_[ji];
  if (!c) return 0.0;
  if (model_.joints[ji].type == JointType::kPrismatic) return static_cast<btSliderConstraint*>(c)->getLinearPos();
  return static_cast<btHingeConstraint*>(c)->getHingeAngle();
}

void Robot::set_joint_motor(int joint, double target_velocity, double max_effort, double dt_s) {
  const auto ji = static_cast<std::size_t>(joint);
  btTypedConstraint* c = joint_constraints_[ji];
  if (!c) return;
  if (model_.joints[ji].type == JointType::kPrismatic) {
    auto* s = static_cast<btSliderConstraint*>(c);
    s->setPoweredLinMotor(true);
    s->setTargetLinMotorVelocity(btScalar(target_velocity));
    s->setMaxLinMotorForce(btScalar(max_effort));
  } else {
    // the motor's limit is an impulse per step: torque × dt (docs/toolchain.md, trap 4)
    static_cast<btHingeConstraint*>(c)->enableAngularMotor(true, btScalar(target_velocity), btScalar(max_effort * dt_s));
  }
}

void Robot::set_kinematic_position(int joint, double q) {
  const auto ji = static_cast<std::size_t>(joint);
  const RobotJoint& j = model_.joints[ji];
  if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic) q = std::clamp(q, j.lower, j.upper);
  kinematic_q_[ji] = q;
}

void Robot::reset(const Eigen::Isometry3d& X_W_root) {
  std::fill(kinematic_q_.begin(), kinematic_q_.end(), 0.0);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    int g = -1;
    for (std::size_t l = 0; l < link_body_.size(); ++l)
      if (link_body_[l] == static_cast<int>(b) && link_group_root_[l] == static_cast<int>(l)) g = static_cast<int>(l);
    const btTransform X_WB = to_bt(X_W_root * model_.X_root_link(g) * X_body_root_[b].inverse());
    btRigidBody* rb = bodies_[b];
    rb->setWorldTransform(X_WB);
    rb->getMotionState()->setWorldTransform(X_WB);
    rb->setInterpolationWorldTransform(X_WB);
    rb->setLinearVelocity(btVector3(0, 0, 0));
    rb->setAngularVelocity(btVector3(0, 0, 0));
    rb->clearForces();
  }
}

void Robot::set_planar_velocity(double v, double omega) {
  const Eigen::Isometry3d X_WR = root_pose();
  const Eigen::Vector3d p_root = X_WR.translation(), w(0.0, 0.0, omega);
  const Eigen::Vector3d v_root = X_WR.linear() * Eigen::Vector3d(v, 0.0, 0.0);
  for (btRigidBody* rb : bodies_) {
    const Eigen::Vector3d p = from_bt(rb->getCenterOfMassPosition());
    rb->setLinearVelocity(to_bt(Eigen::Vector3d(v_root + w.cross(p - p_root))));
    rb->setAngularVelocity(to_bt(w));
  }
}

void Robot::add_joint_rate(int joint, double rate) {
  const RobotJoint& j = model_.joints[static_cast<std::size_t>(joint)];
  btRigidBody* c = body_of_link(j.child);
  const Eigen::Vector3d axis_W = link_pose(j.child).linear() * j.axis;
  c->setAngularVelocity(to_bt(Eigen::Vector3d(from_bt(c->getAngularVelocity()) + rate * axis_W)));
}

}  // namespace fuselab
