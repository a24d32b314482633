#include "web/teach.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <deque>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <set>

#include "core/error.h"
#include "core/files.h"
#include "core/process.h"
#include "experiment/demo_output.h"
#include "experiment/generalization.h"
#include "experiment/paper_report.h"
#include "experiment/runner.h"
#include "render/image.h"
#include "render/renderer.h"
#include "sim/scene_builder.h"
#include "web/http_guard.h"
#include "web/messages.h"
#include "web/server.h"

namespace fuselab::web {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool valid_teacher(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (const char c : id)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) return false;
  return true;
}

std::string default_page_dir() {
  const fs::path d = data_dir();
  std::error_code ec;
  if (fs::exists(d / "web" / "index.html", ec)) return (d / "web").string();
  return (d / "src" / "web" / "page").string();
}

namespace {

/// Validation runs go this many times faster than the drive (wall time).
constexpr double kValidationSpeedup = 4.0;

enum class Phase { kReady, kDriving, kFinished, kValidating, kDone, kError };

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::kReady: return "ready";
    case Phase::kDriving: return "driving";
    case Phase::kFinished: return "finished";
    case Phase::kValidating: return "validating";
    case Phase::kDone: return "done";
    case Phase::kError: return "error";
  }
  return "error";
}

/// The person's stick: what the driver sent last.
class LiveStick : public JoystickSource {
 public:
  explicit LiveStick(const StickAxes* stick) : stick_(stick) {}
  StickAxes next(const DriveState&) override { return *stick_; }

 private:
  const StickAxes* stick_;
};

/// Thrown out of a validation run's step hook when the page asked to leave it (quit, again, discard) or
/// a signal came.
struct LeaveValidation {};

struct Control {
  std::string type;
  int client = 0;
};

class Teach : public ServerHandler {
 public:
  Teach(const TeachOptions& o, LoadedExperiment x, std::size_t demo_index, double duration_s)
      : o_(o), x_(std::move(x)), demo_index_(demo_index), duration_s_(duration_s),
        period_s_(x_.robot_config.physics.control_period_s), footprint_(x_.robot.footprint()) {}

  void serve(Server& server) { server_ = &server; }

  int run();

  // ServerHandler
  void on_open(int client) override;
  void on_text(int client, const std::string& text) override;
  void on_binary(int client) override { error_to(client, "binary messages are not part of the protocol"); }
  void on_close(int client) override;

 private:
  const Demonstration& demo() const { return x_.experiment.demonstrations[demo_index_]; }
  void error_to(int client, const std::string& message);
  void set_phase(Phase p, const std::string& message = "");
  nlohmann::json hello(int client) const;
  void handle(const Control& c);
  void start();
  void tick();
  /// --camera: the PTZ camera's view now, as a `camera` message, when a frame is due.
  void camera_frame();
  /// Writes the drive as a try ending `end`; validates it when asked. False when it could not be written.
  bool end_try(const std::string& end, bool validate);
  void validate(const DemoResult& r);
  nlohmann::json result_message(const DemoResult& r, int n, const std::string& dir, const std::string& end);
  std::optional<std::vector<double>> teacher_weights();
  int write_try(const DemoResult& r, nlohmann::json outcome, std::string& dir);

  TeachOptions o_;
  LoadedExperiment x_;
  std::size_t demo_index_;
  double duration_s_;
  double period_s_;
  Eigen::AlignedBox2d footprint_;
  Server* server_ = nullptr;

  std::set<int> clients_;
  int driver_ = 0;
  StickAxes stick_;
  std::deque<Control> controls_;
  Phase phase_ = Phase::kReady;
  std::unique_ptr<Simulation> sim_;
  long tick_ = 0;
  int collisions_ = 0;
  bool quit_ = false;
  int signal_ = 0;
  std::optional<std::optional<std::vector<double>>> teacher_weights_;
  std::unique_ptr<Renderer> renderer_;       // --camera
  std::unique_ptr<SimulationScene> scene_;   // --camera
  double next_frame_s_ = 0.0;
};

void Teach::error_to(int client, const std::string& message) {
  log_line("client " + std::to_string(client) + ": " + message);
  server_->send(client, nlohmann::json{{"type", "error"}, {"message", message}}.dump());
}

void Teach::set_phase(Phase p, const std::string& message) {
  phase_ = p;
  server_->broadcast(nlohmann::json{{"type", "phase"}, {"state", phase_name(p)}, {"message", message}}.dump());
}

nlohmann::json Teach::hello(int client) const {
  const Experiment& e = x_.experiment;
  return {{"type", "hello"},
          {"role", client == driver_ ? "driver" : "watcher"},
          {"teacher", o_.teacher},
          {"demo", o_.demo},
          {"experiment", o_.experiment},
          {"behaviors", e.behaviors},
          {"colors", behavior_colors(e.behaviors)},
          {"control_period_s", period_s_},
          {"speed", o_.speed},
          {"duration_s", duration_s_},
          {"state", phase_name(phase_)},
          {"camera", o_.camera}};
}

void Teach::on_open(int client) {
  clients_.insert(client);
  const bool driver = driver_ == 0;
  if (driver) driver_ = client;
  server_->send(client, hello(client).dump());
  server_->send(client, geometry_message(x_.world, x_.robot, x_.robot_config, demo().start, std::nullopt).dump());
  if (driver && phase_ == Phase::kDriving) {
    log_line("client " + std::to_string(client) + " drives: resumed");
    set_phase(Phase::kDriving, "resumed");
  }
}

void Teach::on_close(int client) {
  clients_.erase(client);
  if (client != driver_) return;
  driver_ = 0;
  stick_ = StickAxes{};  // a stick nobody holds is centred
  if (phase_ == Phase::kDriving) {
    log_line("the driver disconnected: paused");
    set_phase(Phase::kDriving, "paused: the driver disconnected");
  }
}

void Teach::on_text(int client, const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return error_to(client, "malformed JSON");
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    return error_to(client, "a message is a JSON object with a string \"type\"");
  const std::string type = j["type"];
  static const std::set<std::string> controls = {"start", "finish", "discard", "again", "quit"};
  if (type != "stick" && !controls.count(type)) return error_to(client, "unknown message type '" + type + "'");
  if (client != driver_) return error_to(client, "read-only: this connection watches; only the driver sends '" + type + "'");
  if (type == "stick") {
    double axes[2];
    const char* names[2] = {"linear", "angular"};
    for (int i = 0; i < 2; ++i) {
      if (!j.contains(names[i]) || !j[names[i]].is_number())
        return error_to(client, std::string("stick: \"") + names[i] + "\" must be a number in [-1, 1]");
      axes[i] = j[names[i]].get<double>();
      if (!std::isfinite(axes[i]) || axes[i] < -1.0 || axes[i] > 1.0)
        return error_to(client, std::string("stick: \"") + names[i] + "\" must be a finite number in [-1, 1]");
    }
    stick_ = StickAxes{axes[0] == 0.0 ? 0.0 : axes[0], axes[1] == 0.0 ? 0.0 : axes[1]};  // -0 as +0
    return;
  }
  controls_.push_back({type, client});
  server_->interrupt();
}

void Teach::handle(const Control& c) {
  const auto refuse = [&] { error_to(c.client, "'" + c.type + "' does not apply while " + phase_name(phase_)); };
  if (c.type == "quit") {
    if (phase_ == Phase::kDriving) end_try("interrupted", false);
    quit_ = true;
  } else if (c.type == "start") {
    if (phase_ != Phase::kReady) return refuse();
    start();
  } else if (c.type == "finish") {
    if (phase_ != Phase::kDriving) return refuse();
    end_try("finished", true);
  } else if (c.type == "discard") {
    if (phase_ != Phase::kDriving) return refuse();
    sim_.reset();
    set_phase(Phase::kReady, "discarded");
  } else if (c.type == "again") {
    if (phase_ == Phase::kDriving || phase_ == Phase::kReady) return refuse();
    sim_.reset();
    set_phase(Phase::kReady, "");
  }
}

void Teach::start() {
  const std::uint64_t seed = unit_seed(x_.experiment.seed, demo_index_, 0);
  sim_ = demonstration_simulation(x_, demo_index_, seed, std::make_unique<LiveStick>(&stick_), true);
  sim_->set_duration(duration_s_);
  tick_ = 0;
  collisions_ = 0;
  next_frame_s_ = 0.0;
  set_phase(Phase::kDriving, "");
}

void Teach::tick() {
  sim_->step();
  ++tick_;
  const StickAxes used = sim_->joystick_log()->rows().back().axes;
  server_->broadcast(state_message(*sim_, tick_, used, collisions_, footprint_).dump());
  collisions_ = sim_->outcome().collisions;
  if (o_.camera) camera_frame();
  const EndReason end = sim_->end_reason();
  if (end != EndReason::kRunning) end_try(run_state_name(end), true);
}

void Teach::camera_frame() {
  const PtzConfig& pc = x_.robot_config.camera;
  // a frame at every multiple of the camera's period (at most one a tick: the camera cannot run faster
  // than the control loop here)
  const double period = 1.0 / pc.frame_rate_hz;
  if (next_frame_s_ == 0.0) next_frame_s_ = period;
  if (sim_->time_s() + 1e-9 < next_frame_s_) return;
  while (next_frame_s_ <= sim_->time_s() + 1e-9) next_frame_s_ += period;
  if (!renderer_) {
    renderer_ = std::make_unique<Renderer>();
    scene_ = std::make_unique<SimulationScene>(x_.world);
  }
  // the head's zoom in camera mode; at its initial zoom otherwise (the head does not move then)
  const double hfov = sim_->ptz() ? sim_->ptz()->hfov_rad() : PtzCamera(pc).hfov_rad();
  const Image img = renderer_->render(scene_->update(*sim_), CameraView::perspective(camera_pose(*sim_), hfov, pc.width, pc.height));
  server_->broadcast(nlohmann::json{{"type", "camera"},
                                    {"t_s", sim_->time_s()},
                                    {"width", img.width},
                                    {"height", img.height},
                                    {"png", base64(encode_png(img))}}
                         .dump());
}

int Teach::write_try(const DemoResult& r, nlohmann::json outcome, std::string& dir) {
  const fs::path base = fs::path(o_.out) / o_.teacher;
  std::error_code ec;
  fs::create_directories(base, ec);
  if (ec) throw RunError("cannot create " + base.string() + ": " + ec.message());
  int n = 0;  // the largest try number of this demonstration so far
  for (const auto& entry : fs::directory_iterator(base, ec)) {
    const std::string name = entry.path().filename().string(), prefix = o_.demo + "-";
    if (name.compare(0, prefix.size(), prefix) != 0 || name.size() == prefix.size() || name.size() > prefix.size() + 9) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits[0] == '0') continue;
    n = std::max(n, std::stoi(digits));
  }
  for (++n;; ++n) {
    const fs::path target = base / (o_.demo + "-" + std::to_string(n));
    if (fs::exists(target, ec)) continue;
    const fs::path tmp = base / ("." + o_.demo + "-" + std::to_string(n) + ".tmp." + std::to_string(::getpid()));
    fs::remove_all(tmp, ec);
    if (!fs::create_directory(tmp, ec) || ec) throw RunError("cannot create " + tmp.string() + ": " + ec.message());
    outcome["try"] = n;
    try {
      write_demonstration(tmp.string(), x_, r, outcome);
    } catch (...) {
      fs::remove_all(tmp, ec);
      throw;
    }
    if (fs::exists(target, ec)) {  // another process took this number meanwhile
      fs::remove_all(tmp, ec);
      continue;
    }
    fs::rename(tmp, target, ec);
    if (ec) {
      const std::string why = ec.message();
      fs::remove_all(tmp, ec);
      throw RunError("cannot rename " + tmp.string() + " to " + target.string() + ": " + why);
    }
    dir = target.string();
    return n;
  }
}

std::optional<std::vector<double>> Teach::teacher_weights() {
  if (!teacher_weights_) {
    try {
      const DemoResult scripted = run_demonstration(x_, demo_index_, 0, false, false);
      teacher_weights_ = scripted.learned[default_method_index(x_.experiment)].weights;
    } catch (const RunError& e) {
      log_line(std::string("the scripted teacher gave no weights: ") + e.what());
      teacher_weights_.emplace(std::nullopt);
    }
  }
  return *teacher_weights_;
}

nlohmann::json Teach::result_message(const DemoResult& r, int n, const std::string& dir, const std::string& end) {
  const Experiment& e = x_.experiment;
  const std::size_t def = default_method_index(e);
  std::vector<std::string> methods = {method_name(e.methods[def])};
  for (std::size_t i = 0; i < e.methods.size(); ++i)
    if (i != def) methods.push_back(method_name(e.methods[i]));
  nlohmann::json weights = nlohmann::json::object(), at_bound = nlohmann::json::object();
  for (const auto& l : r.learned) {
    weights[method_name(l.method)] = weights_json(e.behaviors, l.weights);
    at_bound[method_name(l.method)] = l.at_bound;
  }
  nlohmann::json teacher;
  if (const auto w = teacher_weights()) teacher = weights_json(e.behaviors, *w);
  nlohmann::json paper;
  const auto& table = paper_table1();
  if (e.behaviors.size() == 2 && table.count(o_.demo)) {
    const auto& trials = table.at(o_.demo);
    double sum = 0.0;
    for (const double w : trials) sum += w;
    paper = weights_json(e.behaviors, {1.0, sum / static_cast<double>(trials.size())});
  }
  return {{"type", "result"}, {"try", n},          {"dir", dir},          {"end", end},       {"default_method", methods.front()},
          {"methods", methods}, {"weights", weights}, {"at_bound", at_bound}, {"teacher_weights", teacher}, {"paper_weights", paper}};
}

bool Teach::end_try(const std::string& end, bool then_validate) {
  set_phase(Phase::kFinished, end);
  const DemoResult r = demonstration_result(x_, demo_index_, 0, *sim_, true, true, true);
  nlohmann::json outcome = demonstration_outcome_json(x_, r);
  outcome["end"] = end;
  outcome["teacher"] = o_.teacher;
  for (const auto& l : r.learned)  // a method with no usable record: why (knee says so itself)
    if (!l.estimated && l.method != Method::kKnee) {
      outcome["learned"][method_name(l.method)]["estimated"] = false;
      outcome["learned"][method_name(l.method)]["no_estimate"] = l.no_estimate;
    }
  std::string dir;
  int n = 0;
  try {
    n = write_try(r, outcome, dir);
  } catch (const std::exception& ex) {
    const std::string line = std::string("fuselab: run failed: ") + ex.what();
    std::cerr << line << std::endl;
    server_->broadcast(nlohmann::json{{"type", "error"}, {"message", line}}.dump());
    set_phase(Phase::kError, std::string("the try was not written: ") + ex.what());
    return false;
  }
  log_line("try " + std::to_string(n) + " (" + end + ") written to " + dir);
  sim_.reset();
  server_->broadcast(result_message(r, n, dir, end).dump());
  if (then_validate) validate(r);
  return true;
}

void Teach::validate(const DemoResult& r) {
  const Experiment& e = x_.experiment;
  if (e.validation.empty()) return set_phase(Phase::kDone, "");
  set_phase(Phase::kValidating, "");
  const std::size_t m = default_method_index(e);
  const std::vector<double> weights = r.learned[m].weights;
  if (&x_.validation_world != &x_.world && e.validation_world != e.world) {
    nlohmann::json g = geometry_message(x_.validation_world, x_.robot, x_.robot_config, e.validation.front().start, std::nullopt);
    g["world"] = "validation";
    server_->broadcast(g.dump());
  }
  try {
    for (std::size_t s = 0; s < e.validation.size(); ++s) {
      const ValidationStart& vs = e.validation[s];
      const std::optional<ValidationOutcome> expected = vs.expected(o_.demo);
      nlohmann::json begin = {{"type", "validation_begin"},
                              {"start", vs.name},
                              {"expected", expected ? nlohmann::json(expected->name()) : nlohmann::json()},
                              {"pose", {vs.start.x, vs.start.y, vs.start.yaw}}};
      begin["goal"] = vs.judge == Judge::kCorridor
                          ? nlohmann::json()
                          : nlohmann::json{{"x", vs.goal.xy_W.x}, {"y", vs.goal.xy_W.y}, {"radius_m", vs.goal.radius_m}};
      server_->broadcast(begin.dump());
      long tick = 0;
      int collisions = 0;
      Clock::time_point next = Clock::now();
      const auto wall = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_ / (o_.speed * kValidationSpeedup)));
      const auto after_step = [&](Simulation& sim) {
        ++tick;
        nlohmann::json st = state_message(sim, tick, StickAxes{}, collisions, footprint_);
        st["validation"] = vs.name;
        server_->broadcast(st.dump());
        collisions = sim.outcome().collisions;
        next += wall;
        server_->run_until(next);
        if (signal_) throw LeaveValidation{};
        for (auto it = controls_.begin(); it != controls_.end();) {
          if (it->type == "quit" || it->type == "again") throw LeaveValidation{};
          error_to(it->client, "'" + it->type + "' does not apply while validating");
          it = controls_.erase(it);
        }
      };
      const ValidationResult v =
          run_unit_validation(x_, o_.demo, 0, r.seed, m * e.validation.size() + s, weights, false, after_step);
      server_->broadcast(nlohmann::json{{"type", "validation"},
                                        {"start", vs.name},
                                        {"expected", v.expected ? nlohmann::json(v.expected->name()) : nlohmann::json()},
                                        {"observed", v.observed.name()},
                                        {"success", v.success}}
                             .dump());
    }
  } catch (const LeaveValidation&) {
    if (!signal_) set_phase(Phase::kDone, "validation stopped");  // the loop handles the control (quit, again)
    return;
  }
  set_phase(Phase::kDone, "");
}

int Teach::run() {
  server_->watch_signals([this](int sig) {
    signal_ = sig;
    server_->interrupt();
  });
  const auto wall_period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_ / o_.speed));
  Clock::time_point next = Clock::now();
  bool ticking = false;
  while (!quit_ && !signal_) {
    while (!controls_.empty() && !quit_ && !signal_) {
      const Control c = controls_.front();
      controls_.pop_front();
      handle(c);
    }
    if (quit_ || signal_) break;
    if (phase_ == Phase::kDriving && driver_ != 0 && sim_) {
      const Clock::time_point now = Clock::now();
      if (!ticking) {  // starting or resuming: the first tick one period from now
        ticking = true;
        next = now + wall_period;
      } else if (now >= next) {
        tick();
        next += wall_period;
        if (next < now) next = now;  // never a burst of ticks to catch up
      }
      if (phase_ == Phase::kDriving) server_->run_until(next);
    } else {
      ticking = false;
      server_->run_until(Clock::now() + std::chrono::milliseconds(100));
    }
  }
  if (signal_) {
    std::string where;
    if (phase_ == Phase::kDriving && sim_) {
      if (end_try("interrupted", false)) where = "; the try so far was written";
    }
    std::cerr << "fuselab: " << (signal_ == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)") << " while teaching"
              << where << std::endl;
    server_->flush(Clock::now() + std::chrono::milliseconds(300));
    return 128 + signal_;
  }
  set_phase(Phase::kDone, "quit");
  server_->flush(Clock::now() + std::chrono::milliseconds(500));
  return 0;
}

}  // namespace

int run_teach(const TeachOptions& o) {
  if (!valid_teacher(o.teacher)) throw InputError("--teacher", 0, "'" + o.teacher + "': expected 1 to 64 of A-Z a-z 0-9 _ -");
  if (o.port < 0 || o.port > 65535) throw InputError("--port", 0, "expected 0..65535 (0: any free port), got " + std::to_string(o.port));
  if (!std::isfinite(o.speed) || o.speed <= 0.0 || o.speed > 1000.0)
    throw InputError("--speed", 0, "expected a number > 0 and <= 1000");
  if (o.duration_given && (!std::isfinite(o.duration_s) || o.duration_s <= 0.0 || o.duration_s > 1e6))
    throw InputError("--duration", 0, "expected a number of simulated seconds > 0");
  if (o.out.empty()) throw InputError("--out", 0, "must not be empty");
  set_stage("loading the experiment");
  LoadedExperiment x = load_experiment_inputs(o.experiment, o.robot_config, o.robot);
  const std::size_t index = demonstration_index(x.experiment, o.demo, o.experiment);
  const double duration = o.duration_given ? o.duration_s : x.experiment.demonstrations[index].max_duration_s;
  const std::string page = o.page_dir.empty() ? default_page_dir() : o.page_dir;
  std::error_code ec;
  if (fs::exists(o.out, ec) && !fs::is_directory(o.out, ec)) throw InputError("--out", 0, o.out + " is not a folder");
  Teach teach(o, std::move(x), index, duration);
  ServerOptions so;
  so.bind_address = o.bind;
  so.port = o.port;
  so.token = make_token();
  so.page_dir = page;
  Server server(so, teach);
  teach.serve(server);
  if (o.bind != "127.0.0.1")
    log_line("warning: listening on " + o.bind + ", not 127.0.0.1: anyone who can reach it and has the token can drive");
  const std::string host = o.bind == "0.0.0.0" || o.bind == "::" ? "127.0.0.1" : o.bind;
  const std::string shown = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  std::cout << "open http://" << shown << ":" << server.port() << "/?token=" << so.token << std::endl;
  set_stage("teaching");
  return teach.run();
}

}  // namespace fuselab::web
