#include "robot/robot_model.h"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <console_bridge/console.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/files.h"
#include "core/format.h"

namespace fs = std::filesystem;

namespace fuselab {

int RobotModel::link_index(const std::string& n) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return static_cast<int>(i);
  return -1;
}

int RobotModel::joint_index(const std::string& n) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return -1;
}

Eigen::AlignedBox2d RobotModel::footprint() const {
  Eigen::AlignedBox2d box;
  box.setEmpty();
  for (std::size_t li = 0; li < links.size(); ++li) {
    const Eigen::Isometry3d X_RL = X_root_link(static_cast<int>(li));
    for (const auto& c : links[li].collisions) {
      const Aabb a = geometry_aabb(c.geometry, X_RL * c.X_LC);
      box.extend(Eigen::Vector2d(a.min.x(), a.min.y()));
      box.extend(Eigen::Vector2d(a.max.x(), a.max.y()));
    }
  }
  return box;
}

int RobotModel::parent_joint(int link) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].child == link) return static_cast<int>(i);
  return -1;
}

Eigen::Isometry3d RobotModel::X_root_link(int link) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int j = parent_joint(link); j >= 0; j = parent_joint(joints[j].parent)) X = joints[j].X_PJ * X;
  return X;
}

namespace {

// urdfdom reports through console_bridge; capture the messages so they fold into our one error line.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

struct Checker {
  std::string file;
  fs::path base_dir;
  std::vector<std::string> search_path;

  [[noreturn]] void fail(const tinyxml2::XMLElement* e, const std::string& msg) const {
    throw InputError(file, e ? e->GetLineNum() : 0, msg);
  }

  std::vector<double> numbers(const tinyxml2::XMLElement* e, const char* attr, std::size_t count, bool required) const {
    const char* text = e->Attribute(attr);
    if (!text) {
      if (required) fail(e, std::string("<") + e->Name() + "> is missing attribute '" + attr + "'");
      return {};
    }
    std::istringstream ss(text);
    std::vector<double> out;
    std::string tok;
    while (ss >> tok) {
      double v;
      if (!parse_double(tok, v))
        fail(e, std::string("<") + e->Name() + " " + attr + "=\"" + text + "\">: '" + tok + "' is not a finite number");
      out.push_back(v);
    }
    if (out.size() != count)
      fail(e, std::string("<") + e->Name() + " " + attr + "=\"" + text + "\">: expected " + std::to_string(count) +
                  " number" + (count > 1 ? "s" : ""));
    return out;
  }

  double positive(const tinyxml2::XMLElement* e, const char* attr) const {
    const double v = numbers(e, attr, 1, true)[0];
    if (!(v > 0)) fail(e, std::string("<") + e->Name() + " " + attr + ">: must be > 0, got " + format_double(v));
    return v;
  }

  std::string resolve_mesh(const tinyxml2::XMLElement* e, const std::string& uri) const {
    std::vector<fs::path> candidates;
    const std::string pkg = "package://";
    const std::string file_uri = "file://";
    if (uri.rfind(pkg, 0) == 0) {
      const std::string rest = uri.substr(pkg.size());
      std::vector<std::string> roots = search_path;
      if (const char* env = std::getenv("FUSELAB_RESOURCE_PATH")) {
        std::stringstream ss(env);
        std::string item;
        while (std::getline(ss, item, ':'))
          if (!item.empty()) roots.push_back(item);
      }
      roots.push_back((base_dir.parent_path()).string());  // the folder holding this package
      roots.push_back((data_dir() / "models").string());
      for (const auto& r : roots) candidates.push_back(fs::path(r) / rest);
    } else if (uri.rfind(file_uri, 0) == 0) {
      candidates.push_back(uri.substr(file_uri.size()));
    } else {
      const fs::path p(uri);
      candidates.push_back(p.is_absolute() ? p : base_dir / p);
    }
    std::error_code ec;
    for (const auto& c : candidates)
      if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec).string();
    std::string tried;
    for (const auto& c : candidates) tried += (tried.empty() ? "" : ", ") + c.string();
    fail(e, "mesh file not found: " + uri + " (looked in " + tried + ")");
  }

  void geometry(const tinyxml2::XMLElement* owner, Geometry& g) const {
    const auto* geom = owner->FirstChildElement("geometry");
    if (!geom) fail(owner, std::string("<") + owner->Name() + "> has no <geometry>");
    const auto* shape = geom->FirstChildElement();
    if (!shape) fail(geom, "<geometry> is empty");
    const std::string kind = shape->Name();
    if (kind == "box") {
      const auto s = numbers(shape, "size", 3, true);
      for (double v : s)
        if (!(v > 0)) fail(shape, "<box size>: every size must be > 0");
      g.type = GeometryType::kBox;
      g.box_size = {s[0], s[1], s[2]};
    } else if (kind == "cylinder") {
      g.type = GeometryType::kCylinder;
      g.radius = positive(shape, "radius");
      g.length = positive(shape, "length");
    } else if (kind == "sphere") {
      g.type = GeometryType::kSphere;
      g.radius = positive(shape, "radius");
    } else if (kind == "mesh") {
      const char* fn = shape->Attribute("filename");
      if (!fn || !*fn) fail(shape, "<mesh> is missing attribute 'filename'");
      g.type = GeometryType::kMesh;
      g.mesh_path = resolve_mesh(shape, fn);
      const auto s = numbers(shape, "scale", 3, false);
      if (!s.empty()) {
        for (double v : s)
          if (v == 0) fail(shape, "<mesh scale>: a scale of 0 flattens the mesh");
        g.mesh_scale = {s[0], s[1], s[2]};
      }
    } else {
      fail(shape, "unknown geometry <" + kind + "> (expected box, cylinder, sphere or mesh)");
    }
  }

  Eigen::Isometry3d origin(const tinyxml2::XMLElement* owner) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const auto* o = owner->FirstChildElement("origin");
    if (!o) return X;
    const auto xyz = numbers(o, "xyz", 3, false);
    const auto rpy = numbers(o, "rpy", 3, false);
    if (!xyz.empty()) X.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    if (!rpy.empty())
      X.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
    return X;
  }
};

}  // namespace

RobotModel parse_urdf(const std::string& text, const std::string& file, const std::vector<std::string>& search_path) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    std::string why = doc.ErrorStr() ? doc.ErrorStr() : "malformed XML";
    // tinyxml2 prefixes its own "Error=... ErrorID=... Line number=N:"; keep the message after it
    if (auto p = why.find(": "); p != std::string::npos && why.rfind("Error=", 0) == 0) why = why.substr(p + 2);
    throw InputError(file, doc.ErrorLineNum(), "malformed URDF: " + why);
  }
  const auto* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(file, 1, "not a URDF: the root element must be <robot>");

  std::error_code abs_ec;
  Checker chk{file, fs::absolute(fs::path(file), abs_ec).parent_path(), search_path};
  RobotModel model;
  model.file = file;
  model.name = robot->Attribute("name") ? robot->Attribute("name") : "";

  // Named materials at the top level (<robot><material name="..."><color rgba="..."/></material>), which
  // a visual's <material name="..."/> may refer to.
  std::map<std::string, Rgba> materials;
  for (const auto* me = robot->FirstChildElement("material"); me; me = me->NextSiblingElement("material")) {
    const char* name = me->Attribute("name");
    if (!name || !*name) chk.fail(me, "a top-level <material> needs a name");
    if (const auto* col = me->FirstChildElement("color")) {
      const auto rgba = chk.numbers(col, "rgba", 4, true);
      materials[name] = {float(rgba[0]), float(rgba[1]), float(rgba[2]), float(rgba[3])};
    }
  }

  // Links, in file order, checked with their lines.
  for (const auto* le = robot->FirstChildElement("link"); le; le = le->NextSiblingElement("link")) {
    RobotLink link;
    link.line = le->GetLineNum();
    if (!le->Attribute("name") || !*le->Attribute("name")) chk.fail(le, "<link> has no name");
    link.name = le->Attribute("name");
    if (model.link_index(link.name) >= 0) chk.fail(le, "duplicate link '" + link.name + "'");
    if (const auto* in = le->FirstChildElement("inertial")) {
      link.X_LI = chk.origin(in);
      const auto* m = in->FirstChildElement("mass");
      if (!m) chk.fail(in, "<inertial> of link '" + link.name + "' has no <mass>");
      link.mass_kg = chk.numbers(m, "value", 1, true)[0];
      if (!(link.mass_kg > 0)) chk.fail(m, "link '" + link.name + "': mass must be > 0, got " + format_double(link.mass_kg));
      const auto* I = in->FirstChildElement("inertia");
      if (!I) chk.fail(in, "<inertial> of link '" + link.name + "' has no <inertia>");
      const char* names[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
      double v[6];
      for (int k = 0; k < 6; ++k) v[k] = chk.numbers(I, names[k], 1, true)[0];
      link.inertia << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(link.inertia);
      const Eigen::Vector3d ev = es.eigenvalues();
      if (!(ev.minCoeff() > 0))
        chk.fail(I, "link '" + link.name + "': inertia is not positive definite (eigenvalues " + format_double(ev[0]) + ", " +
                        format_double(ev[1]) + ", " + format_double(ev[2]) + ")");
      // principal moments must satisfy the triangle inequality to be a physical body
      if (ev[0] + ev[1] < ev[2] * (1 - 1e-9))
        chk.fail(I, "link '" + link.name + "': inertia violates the triangle inequality (not a physical body)");
    }
    int ci = 0;
    for (const auto* ce = le->FirstChildElement("collision"); ce; ce = ce->NextSiblingElement("collision"), ++ci) {
      CollisionDesc c;
      c.name = ce->Attribute("name") ? ce->Attribute("name") : link.name + "_collision_" + std::to_string(ci);
      c.X_LC = chk.origin(ce);
      chk.geometry(ce, c.geometry);
      link.collisions.push_back(c);
    }
    int vi = 0;
    for (const auto* ve = le->FirstChildElement("visual"); ve; ve = ve->NextSiblingElement("visual"), ++vi) {
      VisualDesc v;
      v.name = ve->Attribute("name") ? ve->Attribute("name") : link.name + "_visual_" + std::to_string(vi);
      v.X_LV = chk.origin(ve);
      chk.geometry(ve, v.geometry);
      // The colour: the visual's <material><color rgba>, else the top-level material it names; with
      // neither, a mesh is drawn in its file's material colours (white here: the renderer multiplies
      // them by this) and a box, cylinder or sphere in the default grey.
      bool colored = false;
      if (const auto* mat = ve->FirstChildElement("material")) {
        if (const auto* col = mat->FirstChildElement("color")) {
          const auto rgba = chk.numbers(col, "rgba", 4, true);
          v.color = {float(rgba[0]), float(rgba[1]), float(rgba[2]), float(rgba[3])};
          colored = true;
        } else if (const char* name = mat->Attribute("name"); name && *name) {
          const auto it = materials.find(name);
          if (it == materials.end())
            chk.fail(mat, "material '" + std::string(name) + "' has no <color> and no top-level <material> of that name gives one");
          v.color = it->second;
          colored = true;
        }
      }
      if (!colored && v.geometry.type == GeometryType::kMesh) v.color = {1.0f, 1.0f, 1.0f, 1.0f};
      link.visuals.push_back(v);
    }
    if (!link.collisions.empty() && link.mass_kg == 0.0 && le->FirstChildElement("inertial") == nullptr) {
      // a link with geometry but no inertial is treated as massless and merged into its parent
    }
    model.links.push_back(std::move(link));
  }
  if (model.links.empty()) throw InputError(file, robot->GetLineNum(), "URDF has no <link>");

  std::set<int> children;
  for (const auto* je = robot->FirstChildElement("joint"); je; je = je->NextSiblingElement("joint")) {
    RobotJoint j;
    j.line = je->GetLineNum();
    if (!je->Attribute("name") || !*je->Attribute("name")) chk.fail(je, "<joint> has no name");
    j.name = je->Attribute("name");
    if (model.joint_index(j.name) >= 0) chk.fail(je, "duplicate joint '" + j.name + "'");
    const std::string type = je->Attribute("type") ? je->Attribute("type") : "";
    if (type == "fixed") j.type = JointType::kFixed;
    else if (type == "continuous") j.type = JointType::kContinuous;
    else if (type == "revolute") j.type = JointType::kRevolute;
    else if (type == "prismatic") j.type = JointType::kPrismatic;
    else chk.fail(je, "joint '" + j.name + "': unsupported type '" + type + "' (expected fixed, continuous, revolute or prismatic)");
    const auto* pe = je->FirstChildElement("parent");
    const auto* ce = je->FirstChildElement("child");
    if (!pe || !pe->Attribute("link")) chk.fail(je, "joint '" + j.name + "' has no <parent link=...>");
    if (!ce || !ce->Attribute("link")) chk.fail(je, "joint '" + j.name + "' has no <child link=...>");
    j.parent = model.link_index(pe->Attribute("link"));
    j.child = model.link_index(ce->Attribute("link"));
    if (j.parent < 0) chk.fail(pe, "joint '" + j.name + "' names a missing parent link '" + pe->Attribute("link") + "'");
    if (j.child < 0) chk.fail(ce, "joint '" + j.name + "' names a missing child link '" + ce->Attribute("link") + "'");
    if (j.parent == j.child) chk.fail(je, "joint '" + j.name + "' joins link '" + pe->Attribute("link") + "' to itself");
    if (!children.insert(j.child).second) chk.fail(ce, "link '" + model.links[j.child].name + "' is the child of two joints");
    j.X_PJ = chk.origin(je);
    if (const auto* ax = je->FirstChildElement("axis")) {
      const auto a = chk.numbers(ax, "xyz", 3, true);
      Eigen::Vector3d axis(a[0], a[1], a[2]);
      if (axis.norm() < 1e-9) chk.fail(ax, "joint '" + j.name + "': axis is zero");
      j.axis = axis.normalized();
    }
    if (const auto* lim = je->FirstChildElement("limit")) {
      const auto lo = chk.numbers(lim, "lower", 1, false);
      const auto hi = chk.numbers(lim, "upper", 1, false);
      const auto ef = chk.numbers(lim, "effort", 1, false);
      const auto ve = chk.numbers(lim, "velocity", 1, false);
      if (!lo.empty()) j.lower = lo[0];
      if (!hi.empty()) j.upper = hi[0];
      if (!ef.empty()) j.effort = ef[0];
      if (!ve.empty()) j.velocity = ve[0];
      if (j.lower > j.upper) chk.fail(lim, "joint '" + j.name + "': limit lower > upper");
      if (j.effort < 0 || j.velocity < 0) chk.fail(lim, "joint '" + j.name + "': effort and velocity limits must be ≥ 0");
    } else if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic) {
      chk.fail(je, "joint '" + j.name + "': a " + type + " joint needs <limit lower upper>");
    }
    model.joints.push_back(j);
  }
  for (std::size_t i = 0; i < model.links.size(); ++i)
    if (!children.count(static_cast<int>(i))) {
      if (model.root >= 0)
        throw InputError(file, model.links[i].line,
                         "link '" + model.links[i].name + "' is not attached: a URDF has one root, and '" +
                             model.links[model.root].name + "' is already one");
      model.root = static_cast<int>(i);
    }
  if (model.root < 0) throw InputError(file, robot->GetLineNum(), "the joints form a loop: no root link");
  // One root and one parent per link still allows a loop of links apart from the root's tree
  // (b -> c -> b); urdfdom accepts that and leaks it, so every link must be reached from the root.
  std::vector<bool> reached(model.links.size(), false);
  std::vector<int> frontier{model.root};
  reached[model.root] = true;
  while (!frontier.empty()) {
    const int parent = frontier.back();
    frontier.pop_back();
    for (const auto& j : model.joints)
      if (j.parent == parent && !reached[j.child]) {
        reached[j.child] = true;
        frontier.push_back(j.child);
      }
  }
  for (std::size_t i = 0; i < model.links.size(); ++i)
    if (!reached[i])
      throw InputError(file, model.links[i].line,
                       "link '" + model.links[i].name + "' is not reached from the root link '" + model.links[model.root].name +
                           "': its joints form a loop");

  // urdfdom must agree that this is a valid URDF (it is the reference parser of the format).
  static std::mutex urdfdom_mutex;
  std::lock_guard<std::mutex> lock(urdfdom_mutex);
  CaptureHandler capture;
  console_bridge::useOutputHandler(&capture);
  const auto parsed = urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();
  if (!parsed)
    throw InputError(file, robot->GetLineNum(),
                     "urdfdom rejects the file: " + (capture.messages.empty() ? std::string("invalid URDF") : capture.messages));
  if (parsed->links_.size() != model.links.size() || parsed->joints_.size() != model.joints.size())
    throw InputError(file, robot->GetLineNum(), "urdfdom reads a different number of links or joints");
  return model;
}

RobotModel load_urdf(const std::string& path, const std::vector<std::string>& search_path) {
  return parse_urdf(read_file(path), path, search_path);
}

}  // namespace fuselab
