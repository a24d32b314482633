#include "world/sdf_loader.h"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <console_bridge/console.h>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <regex>
#include <sdf/sdf.hh>
#include <sstream>

#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "world/world_cache.h"
#include "world/world_check.h"
#include "world/world_prefetch.h"

namespace fuselab {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Library output capture.
//
// libsdformat prints through its Console singleton (captured into a string stream while we load).
// When it cannot read a file as SDF it retries it as URDF, and urdfdom then logs through
// console_bridge ("Could not find the 'robot' element") straight to stderr. console_bridge is not
// linked into this module, so its two functions are looked up at run time; its OutputHandler is
// header-only. What urdfdom says about a file that is not URDF is noise: it is dropped.

class DiscardHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string&, console_bridge::LogLevel, const char*, int) override {}
};

using UseHandlerFn = void (*)(console_bridge::OutputHandler*);
using RestoreHandlerFn = void (*)();

/// Serialises loads: sdf::Console and console_bridge's handler are process-wide.
std::mutex& load_mutex() {
  static std::mutex m;
  return m;
}

/// While alive: sdformat's console writes into `text`, console_bridge writes nowhere.
class CaptureLibraryOutput {
 public:
  CaptureLibraryOutput() {
    auto console = sdf::Console::Instance();
    old_msg_ = console->GetMsgStream().GetStream();
    old_log_ = console->GetLogStream().GetStream();
    console->GetMsgStream().SetStream(&text);
    console->GetLogStream().SetStream(nullptr);
    use_ = reinterpret_cast<UseHandlerFn>(
        dlsym(RTLD_DEFAULT, "_ZN14console_bridge16useOutputHandlerEPNS_13OutputHandlerE"));
    restore_ = reinterpret_cast<RestoreHandlerFn>(
        dlsym(RTLD_DEFAULT, "_ZN14console_bridge28restorePreviousOutputHandlerEv"));
    if (use_ && restore_) use_(&discard_);
  }
  ~CaptureLibraryOutput() {
    auto console = sdf::Console::Instance();
    console->GetMsgStream().SetStream(old_msg_);
    console->GetLogStream().SetStream(old_log_);
    if (use_ && restore_) restore_();
  }
  CaptureLibraryOutput(const CaptureLibraryOutput&) = delete;
  CaptureLibraryOutput& operator=(const CaptureLibraryOutput&) = delete;

  std::ostringstream text;

 private:
  std::ostream* old_msg_ = nullptr;
  std::ostream* old_log_ = nullptr;
  UseHandlerFn use_ = nullptr;
  RestoreHandlerFn restore_ = nullptr;
  DiscardHandler discard_;
};

/// sdformat's console lines without colour codes and "Error [parser.cc:798] " prefixes, and
/// without the URDF-fallback chatter.
std::vector<std::string> clean_console_lines(const std::string& raw) {
  static const std::regex ansi("\x1b\\[[0-9;]*m");
  static const std::regex prefix("^\\s*(Error|Warning|Msg) \\[[^\\]]*\\]\\s*");
  std::vector<std::string> out;
  std::istringstream in(std::regex_replace(raw, ansi, ""));
  std::string line;
  while (std::getline(in, line)) {
    line = std::regex_replace(line, prefix, "");
    if (line.empty()) continue;
    if (line.find("URDF") != std::string::npos || line.find("deprecated model file") != std::string::npos ||
        line.find("parseURDF") != std::string::npos)
      continue;
    if (line.rfind("Unknown error. ", 0) == 0) line = line.substr(15);
    out.push_back(line);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Resource lookup for meshes and <include>: relative to the file, then FUSELAB_RESOURCE_PATH
// (colon-separated folders), then data_dir()/models.

std::vector<fs::path> resource_dirs(const fs::path& base_dir) {
  std::vector<fs::path> dirs;
  if (!base_dir.empty()) dirs.push_back(base_dir);
  if (const char* env = std::getenv("FUSELAB_RESOURCE_PATH"); env && *env) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = s.find(':', start);
      const std::string part = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!part.empty()) dirs.emplace_back(part);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  dirs.push_back(data_dir() / "models");
  return dirs;
}

/// Resolves a mesh or model URI; returns "" when no candidate exists. `tried` lists the candidates.
std::string resolve_uri(const std::string& uri, const fs::path& base_dir, std::vector<std::string>* tried) {
  std::error_code ec;
  auto exists = [&](const fs::path& p) {
    if (tried) tried->push_back(p.string());
    return fs::is_regular_file(p, ec) || fs::is_directory(p, ec);
  };
  std::string rest = uri;
  bool scheme = false;
  for (const char* s : {"model://", "package://"}) {
    if (uri.rfind(s, 0) == 0) {
      rest = uri.substr(std::string(s).size());
      scheme = true;
    }
  }
  if (uri.rfind("file://", 0) == 0) rest = uri.substr(7);
  const fs::path p(rest);
  if (p.is_absolute()) return exists(p) ? p.string() : std::string();
  if (!scheme) {
    const fs::path rel = base_dir.empty() ? p : base_dir / p;
    if (exists(rel)) return fs::absolute(rel, ec).lexically_normal().string();
    return {};
  }
  for (const auto& d : resource_dirs(base_dir)) {
    const fs::path cand = d / p;
    if (exists(cand)) return fs::absolute(cand, ec).lexically_normal().string();
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Conversions and checks.

Eigen::Isometry3d to_iso(const ignition::math::Pose3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.Pos().X(), p.Pos().Y(), p.Pos().Z());
  const auto& q = p.Rot();
  X.linear() = Eigen::Quaterniond(q.W(), q.X(), q.Y(), q.Z()).normalized().toRotationMatrix();
  return X;
}

int line_of(const sdf::ElementPtr& e) { return e && e->LineNumber() ? *e->LineNumber() : 0; }

/// Line of the descendant reached by `path` (element names), or of the deepest element found.
int line_of(sdf::ElementPtr e, std::initializer_list<const char*> path) {
  int line = line_of(e);
  for (const char* name : path) {
    if (!e) break;
    e = e->FindElement(name);
    if (e && line_of(e) > 0) line = line_of(e);
  }
  return line;
}

// The values are converted here and checked by check_world_desc (world_check.h) once the whole world is
// converted; the conversion notes the line of every value it checks, so that the check's error names
// the line of the element that holds it. What only the SDF text can get wrong (unsupported elements,
// fiducial attributes, mesh URIs that resolve to no file) is refused here.
struct Context {
  std::string file;
  fs::path base_dir;
  std::string text;
  std::map<DescPlace, int>* lines = nullptr;
  SdfInputs* inputs = nullptr;  ///< what the parse read besides the text, when asked
  InputError error(int line, const std::string& msg) const { return InputError(file, line, msg); }
  void note(DescPlace at, DescPlace::Field field, int line) const {
    at.field = field;
    (*lines)[at] = line;
  }
};

/// The name of the shape element inside <geometry> ("box", "heightmap", …).
std::string shape_name(const sdf::ElementPtr& geometry) {
  if (!geometry) return "";
  for (auto c = geometry->GetFirstElement(); c; c = c->GetNextElement())
    if (c->GetName() != "empty") return c->GetName();
  return "";
}

Geometry convert_geometry(const Context& ctx, const sdf::Geometry& g, const std::string& owner, int owner_line,
                          const DescPlace& at) {
  using F = DescPlace::Field;
  const sdf::ElementPtr ge = g.Element();
  Geometry out;
  ctx.note(at, F::kGeometry, line_of(ge, {shape_name(ge).c_str()}));
  switch (g.Type()) {
    case sdf::GeometryType::BOX: {
      out.type = GeometryType::kBox;
      const auto s = g.BoxShape()->Size();
      out.box_size = {s.X(), s.Y(), s.Z()};
      ctx.note(at, F::kBoxSize, line_of(ge, {"box", "size"}));
      break;
    }
    case sdf::GeometryType::CYLINDER:
      out.type = GeometryType::kCylinder;
      out.radius = g.CylinderShape()->Radius();
      out.length = g.CylinderShape()->Length();
      ctx.note(at, F::kCylinderRadius, line_of(ge, {"cylinder", "radius"}));
      ctx.note(at, F::kCylinderLength, line_of(ge, {"cylinder", "length"}));
      break;
    case sdf::GeometryType::SPHERE:
      out.type = GeometryType::kSphere;
      out.radius = g.SphereShape()->Radius();
      ctx.note(at, F::kSphereRadius, line_of(ge, {"sphere", "radius"}));
      break;
    case sdf::GeometryType::PLANE: {
      out.type = GeometryType::kPlane;
      const auto n = g.PlaneShape()->Normal();
      const auto s = g.PlaneShape()->Size();
      out.plane_normal = {n.X(), n.Y(), n.Z()};
      out.plane_size = {s.X(), s.Y()};
      ctx.note(at, F::kPlaneNormal, line_of(ge, {"plane", "normal"}));
      ctx.note(at, F::kPlaneSize, line_of(ge, {"plane", "size"}));
      // A unit normal; one that cannot be made one is left as it is, for the check to refuse.
      const double norm = out.plane_normal.allFinite() ? out.plane_normal.norm() : 0.0;
      if (std::isfinite(norm) && norm >= 1e-9) out.plane_normal.normalize();
      break;
    }
    case sdf::GeometryType::MESH: {
      out.type = GeometryType::kMesh;
      const sdf::Mesh* m = g.MeshShape();
      const int line = line_of(ge, {"mesh", "uri"});
      const auto sc = m->Scale();
      out.mesh_scale = {sc.X(), sc.Y(), sc.Z()};
      ctx.note(at, F::kMeshScale, line_of(ge, {"mesh", "scale"}));
      ctx.note(at, F::kMeshPath, line);
      if (m->Uri().empty()) throw ctx.error(line, owner + ": mesh has no <uri>");
      std::vector<std::string> tried;
      out.mesh_path = resolve_uri(m->Uri(), ctx.base_dir, &tried);
      if (ctx.inputs) ctx.inputs->mesh_uris.emplace_back(m->Uri(), out.mesh_path);
      if (out.mesh_path.empty()) {
        std::string msg = owner + ": mesh file not found: " + m->Uri() + " (looked for";
        for (std::size_t i = 0; i < tried.size(); ++i) msg += (i ? ", " : " ") + tried[i];
        throw ctx.error(line, msg + ")");
      }
      break;
    }
    default: {
      const std::string name = shape_name(ge);
      int line = name.empty() ? line_of(ge) : line_of(ge, {name.c_str()});
      if (line == 0) line = owner_line;
      if (name.empty()) throw ctx.error(line, owner + ": no geometry (need box, cylinder, sphere, plane or mesh)");
      throw ctx.error(line, owner + ": unsupported geometry <" + name + "> (supported: box, cylinder, sphere, plane, mesh)");
    }
  }
  return out;
}

/// A double child of `e` along `path`, or `fallback` when any element is absent.
double child_double(const sdf::ElementPtr& e, std::initializer_list<const char*> path, double fallback,
                    int* line_out) {
  sdf::ElementPtr cur = e;
  for (const char* name : path) {
    cur = cur ? cur->FindElement(name) : nullptr;
    if (!cur) return fallback;
  }
  if (line_out) *line_out = line_of(cur);
  return cur->Get<double>();
}

/// 1-based line of the first "<fuselab:fiducial" at or after line `from_line`.
int fiducial_line(const std::string& text, int from_line) {
  std::size_t pos = 0;
  for (int l = 1; l < from_line && pos != std::string::npos; ++l) {
    pos = text.find('\n', pos);
    if (pos != std::string::npos) ++pos;
  }
  if (pos == std::string::npos) return from_line;
  const std::size_t hit = text.find("<fuselab:fiducial", pos);
  if (hit == std::string::npos) return from_line;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(hit), '\n'));
}

std::optional<int> read_fiducial(const Context& ctx, const sdf::ElementPtr& model_el, const std::string& model_name,
                                 const DescPlace& at) {
  std::optional<int> id;
  int search_from = line_of(model_el);
  for (auto c = model_el->GetFirstElement(); c; c = c->GetNextElement()) {
    if (c->GetName() != "fuselab:fiducial") continue;
    const int line = fiducial_line(ctx.text, search_from);
    search_from = line + 1;
    if (id) throw ctx.error(line, "model '" + model_name + "' has more than one <fuselab:fiducial>");
    const sdf::ParamPtr p = c->GetAttribute("id");
    if (!p) throw ctx.error(line, "model '" + model_name + "': <fuselab:fiducial> needs an id attribute");
    long long v = 0;
    const std::string s = p->GetAsString();
    if (!parse_int(s, v)) throw ctx.error(line, "model '" + model_name + "': fiducial id '" + s + "' is not an integer");
    // 0..63 is check_world_desc's; an id beyond an int cannot even be held
    if (v < -1000000 || v > 1000000)
      throw ctx.error(line, "model '" + model_name + "': fiducial id " + s + " is outside 0..63");
    ctx.note(at, DescPlace::Field::kFiducialId, line);
    id = static_cast<int>(v);
  }
  return id;
}

CollisionDesc convert_collision(const Context& ctx, const sdf::Collision& c, const std::string& owner, const DescPlace& at) {
  using F = DescPlace::Field;
  CollisionDesc out;
  out.name = c.Name();
  const std::string who = owner + " collision '" + c.Name() + "'";
  ignition::math::Pose3d X;
  const sdf::Errors errs = c.SemanticPose().Resolve(X);
  if (!errs.empty()) throw ctx.error(line_of(c.Element()), who + ": " + errs.front().Message());
  out.X_LC = to_iso(X);
  ctx.note(at, F::kPose, line_of(c.Element(), {"pose"}));
  out.geometry = convert_geometry(ctx, *c.Geom(), who, line_of(c.Element()), at);
  int line = line_of(c.Element());
  out.laser_retro = child_double(c.Element(), {"laser_retro"}, 0.0, &line);
  ctx.note(at, F::kLaserRetro, line);
  line = line_of(c.Element());
  out.friction = child_double(c.Element(), {"surface", "friction", "ode", "mu"}, out.friction, &line);
  ctx.note(at, F::kFriction, line);
  return out;
}

VisualDesc convert_visual(const Context& ctx, const sdf::Visual& v, const std::string& owner, const DescPlace& at) {
  using F = DescPlace::Field;
  VisualDesc out;
  out.name = v.Name();
  const std::string who = owner + " visual '" + v.Name() + "'";
  ignition::math::Pose3d X;
  const sdf::Errors errs = v.SemanticPose().Resolve(X);
  if (!errs.empty()) throw ctx.error(line_of(v.Element()), who + ": " + errs.front().Message());
  out.X_LV = to_iso(X);
  ctx.note(at, F::kPose, line_of(v.Element(), {"pose"}));
  out.geometry = convert_geometry(ctx, *v.Geom(), who, line_of(v.Element()), at);
  ctx.note(at, F::kColor, line_of(v.Element()));
  if (const sdf::Material* m = v.Material()) {
    const auto d = m->Diffuse();
    out.color = {d.R(), d.G(), d.B(), d.A()};
    ctx.note(at, F::kColor, line_of(m->Element(), {"diffuse"}));
  }
  return out;
}

LinkDesc convert_link(const Context& ctx, const sdf::Link& l, const std::string& model_name, bool is_static, int mi, int li) {
  using F = DescPlace::Field;
  using P = DescPlace::Part;
  LinkDesc out;
  out.name = l.Name();
  const std::string who = "model '" + model_name + "' link '" + l.Name() + "'";
  const DescPlace at{P::kLink, mi, li, -1, F::kPose};
  ignition::math::Pose3d X;
  const sdf::Errors errs = l.SemanticPose().Resolve(X);
  if (!errs.empty()) throw ctx.error(line_of(l.Element()), who + ": " + errs.front().Message());
  out.X_ML = to_iso(X);
  ctx.note(at, F::kPose, line_of(l.Element(), {"pose"}));
  if (!is_static) {
    const auto& inertial = l.Inertial();
    const auto& mm = inertial.MassMatrix();
    out.mass_kg = mm.Mass();
    ctx.note(at, F::kMass, line_of(l.Element(), {"inertial", "mass"}));
    // Principal moments and the rotation of the principal axes into the inertial frame.
    const auto moments = mm.PrincipalMoments();
    const auto axes = mm.PrincipalAxesOffset();
    out.inertia_diag = {moments.X(), moments.Y(), moments.Z()};
    ctx.note(at, F::kInertia, line_of(l.Element(), {"inertial", "inertia"}));
    out.X_LI = to_iso(inertial.Pose()) * to_iso(ignition::math::Pose3d(ignition::math::Vector3d::Zero, axes));
    ctx.note(at, F::kInertialPose, line_of(l.Element(), {"inertial", "pose"}));
  }
  for (uint64_t i = 0; i < l.CollisionCount(); ++i)
    out.collisions.push_back(convert_collision(ctx, *l.CollisionByIndex(i), who, DescPlace{P::kCollision, mi, li, static_cast<int>(i)}));
  for (uint64_t i = 0; i < l.VisualCount(); ++i)
    out.visuals.push_back(convert_visual(ctx, *l.VisualByIndex(i), who, DescPlace{P::kVisual, mi, li, static_cast<int>(i)}));
  return out;
}

ModelDesc convert_model(const Context& ctx, const sdf::Model& m, int mi) {
  ModelDesc out;
  out.name = m.Name();
  out.is_static = m.Static();
  out.source_line = line_of(m.Element());
  const std::string who = "model '" + m.Name() + "'";
  if (m.ModelCount() > 0) throw ctx.error(out.source_line, who + ": nested models are not supported");
  if (m.JointCount() > 0) throw ctx.error(line_of(m.Element(), {"joint"}), who + ": joints are not supported in worlds");
  ignition::math::Pose3d X;
  const sdf::Errors errs = m.SemanticPose().Resolve(X);
  if (!errs.empty()) throw ctx.error(out.source_line, who + ": " + errs.front().Message());
  out.X_WM = to_iso(X);
  const DescPlace at{DescPlace::Part::kModel, mi, -1, -1, DescPlace::Field::kPose};
  ctx.note(at, DescPlace::Field::kPose, line_of(m.Element(), {"pose"}));
  out.fiducial_id = read_fiducial(ctx, m.Element(), m.Name(), at);
  for (uint64_t i = 0; i < m.LinkCount(); ++i)
    out.links.push_back(convert_link(ctx, *m.LinkByIndex(i), m.Name(), out.is_static, mi, static_cast<int>(i)));
  return out;
}

/// One InputError from sdformat's errors and console text: the first error with a line (the
/// innermost element), with what the console said about it.
InputError make_sdf_error(const std::string& file, const sdf::Errors& errors, const std::string& console) {
  const std::vector<std::string> lines = clean_console_lines(console);
  // XML syntax errors come only through the console: "... Error=XML_ERROR_X ... Line number=N[: detail]".
  static const std::regex xml_re("Error=(XML_[A-Z_]+).*Line number=([0-9]+)(: (.*))?");
  for (const auto& l : lines) {
    std::smatch mt;
    if (std::regex_search(l, mt, xml_re)) {
      std::string what = mt[1].str();
      if (what == "XML_ERROR_MISMATCHED_ELEMENT") what = "mismatched or unclosed element";
      else if (what == "XML_ERROR_PARSING") what = "unexpected end of file or unclosed element";
      else if (what == "XML_ERROR_EMPTY_DOCUMENT") what = "empty document";
      std::string msg = "malformed XML: " + what;
      if (mt[4].matched && !mt[4].str().empty()) msg += " (" + mt[4].str() + ")";
      return InputError(file, std::stoi(mt[2].str()), msg);
    }
  }
  int line = 0;
  std::string message;
  for (const auto& e : errors) {
    if (e.LineNumber() && *e.LineNumber() > 0) {
      line = *e.LineNumber();
      message = e.Message();
      break;
    }
  }
  if (message.empty() && !errors.empty()) message = errors.front().Message();
  if (message.rfind("Unable to read SDF string", 0) == 0) message = "cannot read as SDF";
  static const std::regex unknown_re("XML Element\\[([^\\]]*)\\], child of element\\[([^\\]]*)\\], not defined in SDF");
  std::smatch um;
  if (std::regex_search(message, um, unknown_re))
    message = "unknown element <" + um[1].str() + "> in <" + um[2].str() + ">";
  std::string detail;
  for (const auto& l : lines) detail += (detail.empty() ? "" : "; ") + l;
  if (!detail.empty()) message = detail + (message.empty() ? "" : " (" + message + ")");
  if (message.empty()) message = "cannot read as SDF";
  // One line: the app prints `fuselab: FILE:LINE: message`.
  for (char& ch : message)
    if (ch == '\n' || ch == '\r' || ch == '\t') ch = ' ';
  while (!message.empty() && message.back() == ' ') message.pop_back();
  return InputError(file, line, message);
}

}  // namespace

namespace {

/// The folder a world file's relative URIs start from.
fs::path base_dir_of(const std::string& file) {
  std::error_code ec;
  const fs::path p(file);
  return p.has_parent_path() ? p.parent_path() : fs::current_path(ec);
}

}  // namespace

std::string resolve_sdf_uri(const std::string& uri, const std::string& file) {
  return resolve_uri(uri, base_dir_of(file), nullptr);
}

WorldDesc parse_sdf_world(const std::string& sdf_text, const std::string& file) {
  return parse_sdf_world(sdf_text, file, nullptr);
}

WorldDesc parse_sdf_world(const std::string& sdf_text, const std::string& file, SdfInputs* inputs) {
  Context ctx;
  ctx.file = file;
  ctx.text = sdf_text;
  ctx.base_dir = base_dir_of(file);
  ctx.inputs = inputs;
  if (inputs) *inputs = SdfInputs{};
  if (sdf_text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(file, 0, "empty file");

  std::lock_guard<std::mutex> lock(load_mutex());
  sdf::Root root;
  sdf::Errors errors;
  std::string console;
  {
    CaptureLibraryOutput capture;
    sdf::ParserConfig config;
    // A misspelt element (<laser_retr>) is an error, not a silently ignored warning; namespaced
    // extensions such as <fuselab:fiducial> are still accepted.
    config.SetUnrecognizedElementsPolicy(sdf::EnforcementPolicy::ERR);
    config.SetFindCallback([base = ctx.base_dir, inputs](const std::string& uri) {
      if (inputs) inputs->complete = false;  // an <include>: libsdformat reads files of its own
      return resolve_uri(uri, base, nullptr);
    });
    errors = root.LoadSdfString(sdf_text, config);
    console = capture.text.str();
  }
  if (!errors.empty()) throw make_sdf_error(file, errors, console);
  if (root.WorldCount() != 1)
    throw InputError(file, 0, "expected exactly one <world>, found " + std::to_string(root.WorldCount()));
  const sdf::World* w = root.WorldByIndex(0);

  WorldDesc out;
  out.name = w->Name();
  out.file = file;
  std::map<DescPlace, int> lines;
  ctx.lines = &lines;
  for (uint64_t i = 0; i < w->ModelCount(); ++i) out.models.push_back(convert_model(ctx, *w->ModelByIndex(i), static_cast<int>(i)));
  check_world_desc(out, [&](const DescPlace& at) {
    const auto it = lines.find(at);
    if (it != lines.end()) return it->second;
    return at.model >= 0 ? out.models[static_cast<std::size_t>(at.model)].source_line : 0;
  });
  return out;
}

WorldDesc load_sdf_text(const std::string& sdf_text, const std::string& name) {
  WorldCache& cache = world_cache();
  if (std::optional<WorldDesc> w = cache.lookup(name, sdf_text)) return std::move(*w);
  SdfInputs inputs;
  WorldDesc world = parse_sdf_world(sdf_text, name, &inputs);
  cache.store(name, sdf_text, world, inputs);
  return world;
}

WorldDesc load_sdf_world(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "cannot read file (missing or not a file)");
  std::string text = read_file(path);
  if (WorldPrefetch* prefetch = WorldPrefetch::active())
    if (std::optional<WorldDesc> w = prefetch->take(path, text)) return std::move(*w);
  return load_sdf_text(text, path);
}

}  // namespace fuselab
