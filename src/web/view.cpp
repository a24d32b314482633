#include "web/view.h"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>

#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/files.h"
#include "experiment/runner.h"
#include "robot/robot_model.h"
#include "sim/robot_config.h"
#include "world/sdf_loader.h"
#include "web/http_guard.h"
#include "web/messages.h"
#include "web/server.h"
#include "web/teach.h"

namespace fuselab::web {

namespace {

// No WebSocket is served: nothing ever opens.
class FilesOnly : public ServerHandler {
 public:
  void on_open(int) override {}
  void on_text(int, const std::string&) override {}
  void on_binary(int) override {}
  void on_close(int) override {}
};

namespace fs = std::filesystem;

std::optional<nlohmann::json> read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The input files a provenance names (`provenance.inputs`).
std::vector<std::string> provenance_inputs(const nlohmann::json& j) {
  std::vector<std::string> out;
  const auto p = j.find("provenance");
  if (p == j.end() || !p->is_object()) return out;
  const auto in = p->find("inputs");
  if (in == p->end() || !in->is_array()) return out;
  for (const auto& f : *in)
    if (f.is_string()) out.push_back(f.get<std::string>());
  return out;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The worlds the folder's runs were driven in, as teach's geometry messages: per experiment (an
// experiment file among a provenance's inputs) or, for `drive`, per world file (.sdf) with the robot
// config and URDF among the inputs. Files that fail to load are skipped (drawn without walls).
class Worlds {
 public:
  /// The key of the world `inputs` name ("" when none loads): the experiment's name, or "world:PATH".
  std::string key_for(const std::vector<std::string>& inputs) {
    for (const auto& f : inputs)
      if (ends_with(f, ".yaml"))
        if (const std::string k = experiment(f); !k.empty()) return k;
    for (const auto& f : inputs)
      if (ends_with(f, ".sdf")) return world(f, inputs);
    return "";
  }
  const nlohmann::json& json() const { return worlds_; }

 private:
  std::string experiment(const std::string& path) {
    if (const auto it = tried_.find(path); it != tried_.end()) return it->second;
    std::string& key = tried_[path];
    try {
      const LoadedExperiment x = load_experiment_inputs(resolve_data_path(path).string());
      key = x.experiment.name;
      if (worlds_.contains(key)) return key;
      nlohmann::json w;
      const Pose2 start = x.experiment.demonstrations.empty() ? Pose2{} : x.experiment.demonstrations.front().start;
      w["world"] = geometry_message(x.world, x.robot, x.robot_config, start, std::nullopt);
      w["validation_world"] = geometry_message(x.validation_world, x.robot, x.robot_config, start, std::nullopt);
      w["behaviors"] = x.experiment.behaviors;
      w["colors"] = behavior_colors(x.experiment.behaviors);
      w["default_method"] = method_name(x.experiment.default_method);
      w["file"] = path;
      // the validation starts' goals (goal and via judges), drawn with their runs
      nlohmann::json goals = nlohmann::json::object();
      for (const auto& v : x.experiment.validation)
        if (v.judge != Judge::kCorridor)
          goals[v.name] = {{"x", v.goal.xy_W.x}, {"y", v.goal.xy_W.y}, {"radius_m", v.goal.radius_m}};
      w["goals"] = goals;
      worlds_[key] = std::move(w);
    } catch (const std::exception&) {
      key.clear();  // not an experiment (a robot config), or gone
    }
    return key;
  }

  std::string world(const std::string& sdf, const std::vector<std::string>& inputs) {
    const std::string key = "world:" + sdf;
    if (worlds_.contains(key) || tried_.count(key)) return worlds_.contains(key) ? key : "";
    tried_[key] = "";
    try {
      const WorldDesc world = load_sdf_world(resolve_data_path(sdf).string());
      std::string rc = default_robot_config_path();
      for (const auto& f : inputs)
        if (ends_with(f, ".yaml")) rc = resolve_data_path(f).string();
      const RobotConfig config = load_robot_config(rc);
      std::string urdf = resolve_data_path(config.urdf).string();
      for (const auto& f : inputs)
        if (ends_with(f, ".urdf")) urdf = resolve_data_path(f).string();
      const RobotModel robot = load_urdf(urdf);
      nlohmann::json w;
      w["world"] = geometry_message(world, robot, config, Pose2{}, std::nullopt);
      w["validation_world"] = w["world"];
      w["behaviors"] = nlohmann::json::array();
      w["colors"] = nullptr;
      w["default_method"] = nullptr;
      w["goals"] = nlohmann::json::object();
      w["file"] = sdf;
      worlds_[key] = std::move(w);
      return key;
    } catch (const std::exception&) {
      return "";
    }
  }

  nlohmann::json worlds_ = nlohmann::json::object();
  std::map<std::string, std::string> tried_;
};

std::string rel(const fs::path& root, const fs::path& p) { return fs::relative(p, root).generic_string(); }

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// A demo-like folder (demo, drive, a teach try): its files, or nullopt when it has no trajectory or
// recording.
std::optional<nlohmann::json> demo_entry(const fs::path& root, const fs::path& d) {
  nlohmann::json e;
  e["id"] = d == root ? "." : rel(root, d);
  e["kind"] = "demonstration";
  bool any = false;
  for (const auto& [key, name] : std::vector<std::pair<std::string, std::string>>{
           {"trajectory", "trajectory.csv"}, {"recording", "recording.csv"}, {"perception", "perception.csv"},
           {"perception_json", "perception.json"}, {"outcome", "outcome.json"}, {"recording_json", "recording.json"}}) {
    if (is_file(d / name)) {
      e[key] = rel(root, d / name);
      if (key == "trajectory" || key == "recording") any = true;
    } else {
      e[key] = nullptr;
    }
  }
  if (!any) return std::nullopt;
  return e;
}

// What the folder holds, for the page: its demonstrations (demo folders, teach tries, a paper run's
// recordings), its validation runs (units/*.json with path_m; validation.csv) and the worlds of the
// experiments its provenance names, as the teach page's geometry messages.
nlohmann::json folder_index(const fs::path& root) {
  nlohmann::json runs = nlohmann::json::array();
  Worlds worlds;
  std::string kind = "folder";
  // the world of the first of `files` whose provenance names one
  const auto note = [&](const std::vector<fs::path>& files) {
    for (const auto& f : files)
      if (is_file(f))
        if (const auto j = read_json(f))
          if (const std::string k = worlds.key_for(provenance_inputs(*j)); !k.empty()) return k;
    return std::string();
  };
  // the folder itself and up to two levels below (a teach folder: <teacher>/<demo>-<n>/)
  std::vector<fs::path> dirs{root};
  std::error_code ec;
  for (fs::recursive_directory_iterator it(root, fs::directory_options::none, ec), end; !ec && it != end; it.increment(ec)) {
    if (it.depth() > 1) it.disable_recursion_pending();
    const std::string n = it->path().filename().string();
    if (!n.empty() && n[0] == '.') {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_directory(ec) && !it->is_symlink(ec) && n != "recordings" && n != "units" && n != "snapshots") dirs.push_back(it->path());
  }
  std::sort(dirs.begin() + 1, dirs.end());
  for (const auto& d : dirs)
    if (auto e = demo_entry(root, d)) {
      const std::string k = note({d / "outcome.json", d / "recording.json", d / "trajectory.json"});
      (*e)["experiment"] = k.empty() ? nlohmann::json() : nlohmann::json(k);
      if (d != root && kind == "folder") kind = "teach";
      if (d == root) kind = is_file(d / "recording.csv") ? "demo" : "drive";
      runs.push_back(std::move(*e));
    }
  // a paper or run folder
  static const std::regex rec_name(R"(([A-Za-z0-9_-]+)_([A-Za-z0-9-]+)_rep([0-9]+)\.csv)");
  std::vector<fs::path> recs;
  for (const auto& e : fs::directory_iterator(root / "recordings", ec)) recs.push_back(e.path());
  std::sort(recs.begin(), recs.end());
  for (const auto& p : recs) {
    std::smatch m;
    const std::string n = p.filename().string();
    if (!std::regex_match(n, m, rec_name) || n.find("_joystick") != std::string::npos) continue;
    nlohmann::json e;
    e["id"] = rel(root, p.parent_path() / p.stem());
    e["kind"] = "demonstration";
    e["experiment"] = m[1].str();
    e["demo"] = m[2].str();
    e["rep"] = std::stoi(m[3].str());
    e["trajectory"] = nullptr;
    e["recording"] = rel(root, p);
    e["perception"] = nullptr;
    e["outcome"] = nullptr;
    const fs::path js = p.parent_path() / (p.stem().string() + ".json");
    e["recording_json"] = is_file(js) ? nlohmann::json(rel(root, js)) : nlohmann::json();
    note({js});
    runs.push_back(std::move(e));
  }
  nlohmann::json units = nlohmann::json::array();
  std::vector<fs::path> unit_files;
  for (const auto& e : fs::directory_iterator(root / "units", ec))
    if (e.path().extension() == ".json") unit_files.push_back(e.path());
  std::sort(unit_files.begin(), unit_files.end());
  for (const auto& p : unit_files) units.push_back(rel(root, p));
  if (is_file(root / "manifest.json")) {
    // every experiment of the run (a manifest names them all)
    if (const auto m = read_json(root / "manifest.json"))
      for (const auto& f : provenance_inputs(*m))
        if (ends_with(f, ".yaml")) worlds.key_for({f});
    if (const auto m = read_json(root / "manifest.json"); m && m->contains("kind") && (*m)["kind"].is_string())
      kind = (*m)["kind"].get<std::string>();
  }
  nlohmann::json j;
  j["kind"] = kind;
  j["runs"] = runs;
  j["units"] = units;
  j["validation"] = is_file(root / "validation.csv") ? nlohmann::json("validation.csv") : nlohmann::json();
  j["experiments"] = worlds.json();
  j["files"] = "/files/";
  return j;
}

}  // namespace

int run_view(const ViewOptions& o) {
  std::error_code ec;
  if (!std::filesystem::is_directory(o.dir, ec)) throw InputError("view", 0, o.dir + " is not a folder");
  if (o.port < 0 || o.port > 65535) throw InputError("--port", 0, "expected 0..65535 (0: any free port), got " + std::to_string(o.port));
  FilesOnly handler;
  ServerOptions so;
  so.bind_address = o.bind;
  so.port = o.port;
  so.token = make_token();
  so.page_dir = default_page_dir();
  so.index_file = "view.html";
  so.files_dir = o.dir;
  so.websocket = false;
  so.generated["/folder.json"] = {folder_index(o.dir).dump(), "application/json"};
  Server server(so, handler);
  if (o.bind != "127.0.0.1")
    log_line("warning: listening on " + o.bind + ", not 127.0.0.1: anyone who can reach it and has the token can read " + o.dir);
  int signal = 0;
  server.watch_signals([&](int sig) {
    signal = sig;
    server.interrupt();
  });
  const std::string host = o.bind == "0.0.0.0" || o.bind == "::" ? "127.0.0.1" : o.bind;
  const std::string shown = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  std::cout << "open http://" << shown << ":" << server.port() << "/?token=" << so.token << std::endl;
  while (!signal) server.run_until(std::chrono::steady_clock::now() + std::chrono::seconds(1));
  return 128 + signal;
}

}  // namespace fuselab::web
