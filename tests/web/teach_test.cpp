// `fuselab teach` as a child process in the test's own network namespace, driven by a Beast
// WebSocket client: the protocol, the security rules, pausing, signals, the try's files and replay.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <regex>

#include "sim/robot_config.h"
#include "web_client.h"
#include "world/sdf_loader.h"

namespace fuselab::test {
namespace {

const std::string kExperiment = "config/scenario1.yaml";

class Teach : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(enter_private_network(), ""); }

  /// `fuselab teach config/scenario1.yaml --demo medium --port 0 --out OUT --speed 20` and `extra`.
  std::unique_ptr<TeachServer> start(std::vector<std::string> extra = {}, rlim_t file_size_limit = 0) {
    std::vector<std::string> args = {kExperiment, "--demo", "medium", "--port", "0", "--out", out().string(), "--speed", "20"};
    args.insert(args.end(), extra.begin(), extra.end());
    const fs::path cap = tmp_.path() / ("cap" + std::to_string(++servers_));
    fs::create_directories(cap);
    auto s = std::make_unique<TeachServer>(args, cap, file_size_limit);
    EXPECT_TRUE(s->ok()) << s->line() << s->err();
    return s;
  }
  fs::path out() const { return tmp_.path() / "out"; }
  std::string ws(const TeachServer& s) const { return "/ws?token=" + s.token(); }

  /// Reads hello and geometry; true when they came in that order.
  static bool greet(WsClient& c, const std::string& role = "driver") {
    const nlohmann::json h = c.next();
    const nlohmann::json g = c.next();
    EXPECT_TRUE(h.is_object() && g.is_object()) << c.error();
    return h.is_object() && g.is_object() && h.value("type", "") == "hello" && h.value("role", "") == role &&
           g.value("type", "") == "geometry";
  }
  /// The next state message; every message in between must be a phase (none may be skipped).
  static nlohmann::json next_state(WsClient& c) {
    for (;;) {
      nlohmann::json j = c.next();
      if (!j.is_object()) return nlohmann::json::object();  // the read failed: a state of nothing
      if (j.value("type", "") != "phase") return j;
    }
  }

  TempDir tmp_;
  int servers_ = 0;
};

TEST_F(Teach, HelloAndGeometryThenOneStatePerTick) {
  auto s = start();
  ASSERT_TRUE(s->ok());
  WsClient c(s->port(), ws(*s));
  ASSERT_TRUE(c.open()) << c.error();
  const nlohmann::json h = c.next();
  EXPECT_EQ(h["type"], "hello");
  EXPECT_EQ(h["role"], "driver");
  EXPECT_EQ(h["teacher"], "anonymous");
  EXPECT_EQ(h["demo"], "medium");
  EXPECT_EQ(h["behaviors"], nlohmann::json({"avoid", "wander"}));
  EXPECT_EQ(h["state"], "ready");
  EXPECT_DOUBLE_EQ(h["control_period_s"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(h["speed"].get<double>(), 20.0);
  EXPECT_TRUE(std::regex_match(h["colors"]["avoid"].get<std::string>(), std::regex("#[0-9a-f]{6}")));
  EXPECT_EQ(h["colors"]["fused"], "#000000");
  const nlohmann::json g = c.next();
  ASSERT_EQ(g["type"], "geometry");
  // the world's box and cylinder collisions, counted here from the SDF
  const WorldDesc w = load_sdf_world(std::string(FUSELAB_SOURCE_DIR) + "/worlds/scenario1.sdf");
  std::size_t shapes = 0;
  for (const auto& m : w.models)
    if (!m.is_ground())
      for (const auto& l : m.links)
        for (const auto& col : l.collisions)
          shapes += col.geometry.type == GeometryType::kBox || col.geometry.type == GeometryType::kCylinder;
  EXPECT_EQ(g["walls"].size(), shapes);
  const Aabb b = w.bounds(0.0);
  EXPECT_DOUBLE_EQ(g["bounds"][0].get<double>(), b.min.x());
  EXPECT_DOUBLE_EQ(g["bounds"][3].get<double>(), b.max.y());
  EXPECT_DOUBLE_EQ(g["start"]["x"].get<double>(), -3.0);
  EXPECT_DOUBLE_EQ(g["start"]["y"].get<double>(), 0.0);
  EXPECT_TRUE(g["goal"].is_null());
  EXPECT_EQ(g["laser"]["angles_rad"].size(), 181u);
  EXPECT_NEAR(g["laser"]["angles_rad"][0].get<double>(), -M_PI / 2, 1e-12);
  EXPECT_EQ(g["footprint"].size(), 4u);

  c.send(nlohmann::json{{"type", "start"}});
  const nlohmann::json p = c.next();
  EXPECT_EQ(p["type"], "phase");
  EXPECT_EQ(p["state"], "driving");
  for (int k = 1; k <= 20; ++k) {
    const nlohmann::json st = next_state(c);
    ASSERT_EQ(st["type"], "state") << st;
    EXPECT_EQ(st["tick"], k);
    EXPECT_NEAR(st["t_s"].get<double>(), 0.1 * k, 1e-9);
    EXPECT_EQ(st["ranges"].size(), 181u);
    EXPECT_EQ(st["intensities"].size(), 181u);
    EXPECT_TRUE(st["vectors"].contains("avoid") && st["vectors"].contains("wander"));
    EXPECT_NEAR(st["fused"][0].get<double>(), st["vectors"]["avoid"][0].get<double>() + st["vectors"]["wander"][0].get<double>(), 1e-9);
    EXPECT_EQ(st["outcome"], "running");
    EXPECT_EQ(st["stick"], nlohmann::json({0.0, 0.0}));
  }
}

TEST_F(Teach, NoTokenOrAWrongOneIs403OnGetAndUpgrade) {
  auto s = start();
  ASSERT_TRUE(s->ok());
  EXPECT_EQ(http_get(s->port(), "/?token=" + s->token()).result_int(), 200u);
  EXPECT_EQ(http_get(s->port(), "/").result_int(), 403u);
  EXPECT_EQ(http_get(s->port(), "/app.js").result_int(), 403u);
  EXPECT_EQ(http_get(s->port(), "/?token=00000000000000000000000000000000").result_int(), 403u);
  EXPECT_EQ(http_get(s->port(), "/", {{"Cookie", "fuselab_token_" + std::to_string(s->port()) + "=0123"}}).result_int(), 403u);
  EXPECT_FALSE(WsClient(s->port(), "/ws").open());
  EXPECT_FALSE(WsClient(s->port(), "/ws?token=ffffffffffffffffffffffffffffffff").open());
  EXPECT_EQ(upgrade_status(s->port(), "/ws"), 403u);
  EXPECT_EQ(upgrade_status(s->port(), "/ws?token=ffffffffffffffffffffffffffffffff"), 403u);
  EXPECT_EQ(upgrade_status(s->port(), "/ws?token=" + s->token()), 101u);
}

TEST_F(Teach, TheFirstPageLoadSetsTheCookieThatLaterRequestsUse) {
  auto s = start();
  ASSERT_TRUE(s->ok());
  const auto r = http_get(s->port(), "/?token=" + s->token());
  ASSERT_EQ(r.result_int(), 200u);
  const std::string cookie(r[http::field::set_cookie]);
  const std::string name = "fuselab_token_" + std::to_string(s->port());
  EXPECT_EQ(cookie, name + "=" + s->token() + "; Path=/; HttpOnly; SameSite=Strict");
  EXPECT_EQ(std::string(r[http::field::content_type]), "text/html; charset=utf-8");
  EXPECT_EQ(r.body(), slurp(fs::path(FUSELAB_SOURCE_DIR) / "src/web/page/index.html"));
  EXPECT_EQ(http_get(s->port(), "/", {{"Cookie", name + "=" + s->token()}}).result_int(), 200u);
}

TEST_F(Teach, AForeignHostOrOriginIs403OnGetAndUpgrade) {
  auto s = start();
  ASSERT_TRUE(s->ok());
  const std::string q = "/?token=" + s->token(), port = std::to_string(s->port());
  EXPECT_EQ(http_get(s->port(), q, {}, "evil.example:" + port).result_int(), 403u);
  EXPECT_EQ(http_get(s->port(), q, {}, "127.0.0.1:1").result_int(), 403u);
  EXPECT_EQ(http_get(s->port(), q, {{"Origin", "http://evil.example"}}).result_int(), 403u);
  EXPECT_EQ(http_get(s->port(), q, {{"Origin", "http://localhost:" + port}}).result_int(), 200u);
  EXPECT_EQ(http_get(s->port(), q, {}, "localhost:" + port).result_int(), 200u);
  EXPECT_FALSE(WsClient(s->port(), ws(*s), "http://evil.example").open());
  EXPECT_FALSE(WsClient(s->port(), ws(*s), "", "evil.example:" + port).open());
  EXPECT_EQ(upgrade_status(s->port(), ws(*s), "http://evil.example"), 403u);
  EXPECT_EQ(upgrade_status(s->port(), ws(*s), "", "evil.example:" + port), 403u);
  EXPECT_EQ(upgrade_status(s->port(), ws(*s), "http://localhost:" + port), 101u);
  WsClient good(s->port(), ws(*s), "http://127.0.0.1:" + port);
  EXPECT_TRUE(good.open()) << good.error();
}

TEST_F(Teach, TraversalInEveryFormIs404) {
  // a page folder of the test's with a link leading out (FUSELAB_DATA_DIR/web)
  const fs::path data = tmp_.path() / "data";
  fs::create_directories(data / "web");
  for (const char* d : {"models", "worlds", "config"}) fs::create_directory_symlink(fs::path(FUSELAB_SOURCE_DIR) / d, data / d);
  std::ofstream(data / "web" / "index.html") << "<p>test page</p>";
  std::ofstream(data / "secret.txt") << "secret";
  fs::create_symlink(data / "secret.txt", data / "web" / "link.txt");
  ::setenv("FUSELAB_DATA_DIR", data.c_str(), 1);
  auto s = start();
  ::unsetenv("FUSELAB_DATA_DIR");
  ASSERT_TRUE(s->ok());
  const std::string t = "?token=" + s->token();
  EXPECT_EQ(http_get(s->port(), "/" + t).body(), "<p>test page</p>");
  for (const std::string& p : std::vector<std::string>{"/../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E/secret.txt", "/..%2fsecret.txt",
                              "/%2f..%2fsecret.txt", "//secret.txt", "/web/../../secret.txt", "/link.txt", "/nothing.js",
                              std::string("/") + data.string() + "/secret.txt"})
    EXPECT_EQ(http_get(s->port(), p + t).result_int(), 404u) << p;
}

TEST_F(Teach, BadMessagesGetAnErrorAndTheConnectionStaysOpen) {
  auto s = start();
  ASSERT_TRUE(s->ok());
  WsClient c(s->port(), ws(*s));
  ASSERT_TRUE(greet(c));
  for (const std::string bad : {"{not json", "[1,2]", "{\"type\":\"fly\"}", "{\"type\":7}",
                                "{\"type\":\"stick\",\"linear\":NaN,\"angular\":0}",
                                "{\"type\":\"stick\",\"linear\":1e999,\"angular\":0}",
                                "{\"type\":\"stick\",\"linear\":0.5}", "{\"type\":\"stick\",\"linear\":1.5,\"angular\":0}",
                                "{\"type\":\"stick\",\"linear\":\"x\",\"angular\":0}"}) {
    c.send(bad);
    const nlohmann::json e = c.next();
    EXPECT_EQ(e.value("type", ""), "error") << bad << " gave " << e;
    EXPECT_FALSE(e.value("message", "").empty());
  }
  c.send(nlohmann::json{{"type", "start"}});
  EXPECT_EQ(c.next()["state"], "driving");
  EXPECT_EQ(next_state(c)["tick"], 1);
  EXPECT_NE(s->err().find("malformed JSON"), std::string::npos);  // logged on stderr, one line each
}

TEST_F(Teach, AMessageOver64KiBCloses1009AndTheSessionGoesOn) {
  auto s = start();
  ASSERT_TRUE(s->ok());
  WsClient driver(s->port(), ws(*s));
  ASSERT_TRUE(greet(driver));
  driver.send(nlohmann::json{{"type", "start"}});
  EXPECT_EQ(driver.next()["state"], "driving");
  EXPECT_EQ(next_state(driver)["tick"], 1);
  WsClient big(s->port(), ws(*s));
  ASSERT_TRUE(greet(big, "watcher"));
  big.send(std::string(65 * 1024, ' '));
  nlohmann::json j;
  do j = big.next();
  while (!j.is_null());
  EXPECT_EQ(big.close_code(), 1009);
  long last = 1;
  for (int i = 0; i < 10; ++i) {
    const nlohmann::json st = next_state(driver);
    ASSERT_EQ(st["type"], "state");
    EXPECT_EQ(st["tick"].get<long>(), last + 1);
    last = st["tick"];
  }
  // the driver's own oversized message closes it too, and a reconnect drives on
  driver.send(std::string(65 * 1024, 'x'));
  do j = driver.next();
  while (!j.is_null());
  EXPECT_EQ(driver.close_code(), 1009);
  WsClient again(s->port(), ws(*s));
  ASSERT_TRUE(greet(again, "driver"));
  const nlohmann::json st = next_state(again);
  ASSERT_EQ(st["type"], "state");
  EXPECT_GT(st["tick"].get<long>(), last);
}

TEST_F(Teach, ASecondClientOnlyWatches) {
  auto s = start();
  ASSERT_TRUE(s->ok());
  WsClient driver(s->port(), ws(*s));
  ASSERT_TRUE(greet(driver, "driver"));
  WsClient watcher(s->port(), ws(*s));
  ASSERT_TRUE(greet(watcher, "watcher"));
  for (const std::string m : {"{\"type\":\"start\"}", "{\"type\":\"quit\"}", "{\"type\":\"stick\",\"linear\":1,\"angular\":0}"}) {
    watcher.send(m);
    const nlohmann::json e = watcher.next();
    EXPECT_EQ(e["type"], "error") << m;
    EXPECT_NE(e["message"].get<std::string>().find("read-only"), std::string::npos);
  }
  driver.send(nlohmann::json{{"type", "start"}});
  EXPECT_EQ(watcher.next()["state"], "driving");  // the watcher sees the drive
  const nlohmann::json st = next_state(watcher);
  EXPECT_EQ(st["tick"], 1);
  EXPECT_EQ(st["stick"], nlohmann::json({0.0, 0.0}));  // its stick was refused
}

// Drives with `stick` until the duration ends the run; returns the result message.
nlohmann::json drive_to_result(WsClient& c, double linear, double angular) {
  c.send(nlohmann::json{{"type", "stick"}, {"linear", linear}, {"angular", angular}});
  c.send(nlohmann::json{{"type", "start"}});
  return c.next("result");
}

TEST_F(Teach, AConstantStickGoesTheDistanceTheTeleopMappingAndTheAccelerationLimitGive) {
  auto s = start({"--duration", "5"});
  ASSERT_TRUE(s->ok());
  WsClient c(s->port(), ws(*s));
  ASSERT_TRUE(greet(c));
  const nlohmann::json r = drive_to_result(c, 0.25, 0.0);
  ASSERT_EQ(r["type"], "result") << r;
  EXPECT_EQ(r["end"], "duration");
  EXPECT_EQ(r["try"], 1);
  const fs::path dir = out() / "anonymous" / "medium-1";
  EXPECT_EQ(fs::path(r["dir"].get<std::string>()), dir);
  // v = axis · v_max, reached at the drive's acceleration limit: a ramp, then cruise
  const RobotConfig rc = load_robot_config(std::string(FUSELAB_SOURCE_DIR) + "/config/pioneer3dx.yaml");
  const double v = 0.25 * rc.teleop.v_max_mps, a = rc.drive.accel_mps2, T = 5.0;
  const double t_ramp = v / a, expected = 0.5 * a * t_ramp * t_ramp + v * (T - t_ramp);
  const nlohmann::json outcome = nlohmann::json::parse(slurp(dir / "outcome.json"));
  EXPECT_EQ(outcome["end"], "duration");
  EXPECT_EQ(outcome["try"], 1);
  EXPECT_NEAR(outcome["duration_s"].get<double>(), T, 1e-9);
  EXPECT_NEAR(outcome["distance_m"].get<double>(), expected, 0.02 * expected) << "expected " << expected;
  EXPECT_NEAR(outcome["final"]["y_m"].get<double>(), 0.0, 0.01);
  // every row of joystick.csv is the stick the tick used
  const auto rows = csv_rows(dir / "joystick.csv");
  ASSERT_EQ(rows.size(), 51u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i][1], "0.25") << i;
}

TEST_F(Teach, TheTryHoldsWhatDemoWritesAndDriveReplaysIt) {
  auto s = start({"--duration", "6", "--teacher", "ada"});
  ASSERT_TRUE(s->ok());
  WsClient c(s->port(), ws(*s));
  ASSERT_TRUE(greet(c));
  c.send(nlohmann::json{{"type", "start"}});
  // a person's stick: changes at uneven moments
  for (int i = 0; i < 12; ++i) {
    c.send(nlohmann::json{{"type", "stick"}, {"linear", 0.1 + 0.05 * (i % 4)}, {"angular", 0.1 * ((i % 3) - 1)}});
    next_state(c);
    next_state(c);
  }
  const nlohmann::json r = c.next("result");
  ASSERT_EQ(r["type"], "result");
  EXPECT_EQ(r["default_method"], "knee");
  EXPECT_EQ(r["methods"][0], "knee");
  EXPECT_EQ(r["methods"].size(), 4u);
  EXPECT_TRUE(r["weights"].contains("paper") && r["weights"]["knee"].contains("wander"));
  EXPECT_DOUBLE_EQ(r["paper_weights"]["wander"].get<double>(), (3.8 + 3.2 + 3.3) / 3);
  EXPECT_TRUE(r["teacher_weights"].is_object());
  const fs::path dir = out() / "ada" / "medium-1";
  // the same files as `fuselab demo` writes
  const Result demo = run_fuselab({"demo", kExperiment, "--demo", "medium", "--out", (tmp_.path() / "demo").string()},
                                  FUSELAB_SOURCE_DIR, tmp_.path());
  ASSERT_EQ(demo.exit_code, 0) << demo.err;
  EXPECT_EQ(listing(dir), listing(tmp_.path() / "demo"));
  // the replay: the same trajectory rows
  const Result replay = run_fuselab({"drive", "worlds/scenario1.sdf", "--start", "-3,0,0", "--joystick", (dir / "joystick.csv").string(),
                                     "--duration", "6", "--out", (tmp_.path() / "replay").string()},
                                    FUSELAB_SOURCE_DIR, tmp_.path());
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const auto taught = csv_rows(dir / "trajectory.csv"), replayed = csv_rows(tmp_.path() / "replay" / "trajectory.csv");
  ASSERT_GT(taught.size(), 50u);
  ASSERT_GE(replayed.size(), taught.size());
  for (std::size_t i = 0; i < taught.size(); ++i) EXPECT_EQ(replayed[i], taught[i]) << "row " << i;
  // validation: every start of the experiment, then done
  const nlohmann::json vb = c.next("validation_begin");
  EXPECT_EQ(vb["start"], "narrow");
  EXPECT_EQ(vb["expected"], "refused");
  for (const std::string start : {"narrow", "medium", "wide"}) {
    const nlohmann::json v = c.next("validation");
    ASSERT_EQ(v["type"], "validation");
    EXPECT_EQ(v["start"], start);
    EXPECT_EQ(v["success"].get<bool>(), v["expected"] == v["observed"]);
  }
  EXPECT_EQ(c.next("phase")["state"], "done");
  // and learn reads the recording: weights, or (where the stick's timing left the learner no usable
  // record: which tick took which stick is the wall clock's) exit 2 with its one no-estimate line
  const Result learn = run_fuselab({"learn", (dir / "recording.csv").string(), "--behaviors", "avoid,wander", "--json"},
                                   FUSELAB_SOURCE_DIR, tmp_.path());
  if (learn.exit_code == 0) {
    EXPECT_TRUE(nlohmann::json::parse(learn.out).contains("weights")) << learn.out;
  } else {
    EXPECT_EQ(learn.exit_code, 2) << learn.err;
    EXPECT_EQ(std::count(learn.err.begin(), learn.err.end(), '\n'), 1) << learn.err;
    EXPECT_NE(learn.err.find("no estimate"), std::string::npos) << learn.err;
  }
}

TEST_F(Teach, ADisconnectPausesAndAReconnectResumesWithNoTickLostOrDoubled) {
  auto s = start({"--duration", "4"});
  ASSERT_TRUE(s->ok());
  long seen = 0;
  {
    WsClient c(s->port(), ws(*s));
    ASSERT_TRUE(greet(c));
    c.send(nlohmann::json{{"type", "stick"}, {"linear", 0.2}, {"angular", 0.0}});
    c.send(nlohmann::json{{"type", "start"}});
    for (int i = 0; i < 8; ++i) seen = next_state(c)["tick"];
    c.drop();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // 120 ticks' worth at --speed 20
  WsClient c(s->port(), ws(*s));
  ASSERT_TRUE(greet(c, "driver"));
  // paused: the next state is only a few ticks on (those sent before the server saw the close)
  const nlohmann::json st = next_state(c);
  ASSERT_EQ(st["type"], "state");
  EXPECT_GT(st["tick"].get<long>(), seen);
  EXPECT_LE(st["tick"].get<long>(), seen + 6);
  EXPECT_EQ(st["stick"], nlohmann::json({0.0, 0.0}));  // nobody holds the stick after a disconnect
  c.send(nlohmann::json{{"type", "stick"}, {"linear", 0.3}, {"angular", 0.0}});
  const nlohmann::json r = c.next("result");
  ASSERT_EQ(r["end"], "duration");
  const auto rows = csv_rows(fs::path(r["dir"].get<std::string>()) / "joystick.csv");
  ASSERT_EQ(rows.size(), 41u);  // 4 s of 0.1 s ticks, each once
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_NEAR(std::stod(rows[i][0]), 0.1 * static_cast<double>(i - 1), 1e-9) << i;
  EXPECT_EQ(rows[1][1], "0.2");
  EXPECT_EQ(rows.back()[1], "0.3");
}

TEST_F(Teach, SigintWhileDrivingLeavesAnInterruptedTryThatLearnReads) {
  auto s = start();
  ASSERT_TRUE(s->ok());
  WsClient c(s->port(), ws(*s));
  ASSERT_TRUE(greet(c));
  // into the corridor, where avoid sees the walls (before it, avoid's vector is zero and no learner
  // could tell its weight)
  c.send(nlohmann::json{{"type", "stick"}, {"linear", 0.3}, {"angular", 0.02}});
  c.send(nlohmann::json{{"type", "start"}});
  long tick = 0;
  for (int i = 0; i < 100; ++i) tick = next_state(c)["tick"];
  s->process().send(SIGINT);
  const Result r = s->process().wait(std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const fs::path dir = out() / "anonymous" / "medium-1";
  const nlohmann::json outcome = nlohmann::json::parse(slurp(dir / "outcome.json"), nullptr, false);
  ASSERT_TRUE(outcome.is_object());
  EXPECT_EQ(outcome["end"], "interrupted");
  EXPECT_EQ(outcome["try"], 1);
  EXPECT_GE(outcome["duration_s"].get<double>(), 0.1 * static_cast<double>(tick) - 1e-9);
  for (const auto& e : fs::recursive_directory_iterator(out()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  fs::create_directories(tmp_.path() / "cap");
  const Result learn = run_fuselab({"learn", (dir / "recording.csv").string(), "--behaviors", "avoid,wander", "--method", "knee", "--json"},
                                   FUSELAB_SOURCE_DIR, tmp_.path() / "cap");
  EXPECT_EQ(learn.exit_code, 0) << learn.err << learn.out;
  const nlohmann::json learned = nlohmann::json::parse(learn.out, nullptr, false);
  ASSERT_TRUE(learned.is_object()) << learn.out;
  EXPECT_EQ(learned["used_records"].get<long>() + learned["dropped_records"].get<long>(),
            static_cast<long>(csv_rows(dir / "recording.csv").size()) - 1);  // every row of the try read
}

TEST_F(Teach, SigtermWhenIdleExits143AndQuitExits0) {
  {
    auto s = start();
    ASSERT_TRUE(s->ok());
    s->process().send(SIGTERM);
    EXPECT_EQ(s->process().wait(std::chrono::seconds(30)).exit_code, 143);
  }
  auto s = start();
  ASSERT_TRUE(s->ok());
  WsClient c(s->port(), ws(*s));
  ASSERT_TRUE(greet(c));
  c.send(nlohmann::json{{"type", "start"}});
  next_state(c);
  c.send(nlohmann::json{{"type", "quit"}});
  EXPECT_EQ(s->process().wait(std::chrono::seconds(30)).exit_code, 0);
  // quit while driving wrote the drive as an interrupted try
  EXPECT_EQ(nlohmann::json::parse(slurp(out() / "anonymous" / "medium-1" / "outcome.json"))["end"], "interrupted");
}

TEST_F(Teach, TriesAreAddedNumberedAndDiscardWritesNothing) {
  // 600 s of simulated time is 30 s of wall time at --speed 20: no try runs out before the page's
  // discard or finish arrives, however loaded the machine (the duration's end has its own tests)
  auto s = start({"--duration", "600"});
  ASSERT_TRUE(s->ok());
  WsClient c(s->port(), ws(*s));
  ASSERT_TRUE(greet(c));
  c.send(nlohmann::json{{"type", "start"}});
  next_state(c);
  c.send(nlohmann::json{{"type", "discard"}});
  EXPECT_EQ(c.next("phase")["state"], "ready");
  EXPECT_FALSE(fs::exists(out() / "anonymous" / "medium-1"));
  for (const long n : {1L, 2L}) {
    if (n > 1) {
      c.send(nlohmann::json{{"type", "again"}});
      nlohmann::json p;
      do p = c.next("phase");
      while (!p.is_null() && p["state"] != "ready");
    }
    c.send(nlohmann::json{{"type", "start"}});
    next_state(c);
    c.send(nlohmann::json{{"type", "finish"}});
    const nlohmann::json r = c.next("result");
    EXPECT_EQ(r["try"], n) << r;
    EXPECT_EQ(r["end"], "finished") << r;
    EXPECT_TRUE(fs::exists(out() / "anonymous" / ("medium-" + std::to_string(n)) / "outcome.json")) << n;
  }
  EXPECT_FALSE(fs::exists(out() / "anonymous" / "medium-3"));
}

TEST_F(Teach, AFullDiskIsOneLineAndAnErrorToThePageAndNothingHalfWritten) {
  auto s = start({"--duration", "3"}, 20000);  // no file may grow past 20 kB: the recording does
  ASSERT_TRUE(s->ok());
  WsClient c(s->port(), ws(*s));
  ASSERT_TRUE(greet(c));
  c.send(nlohmann::json{{"type", "start"}});
  const nlohmann::json e = c.next("error");
  ASSERT_EQ(e["type"], "error");
  EXPECT_NE(e["message"].get<std::string>().find("run failed"), std::string::npos);
  EXPECT_EQ(c.next("phase")["state"], "error");
  EXPECT_FALSE(fs::exists(out() / "anonymous" / "medium-1"));
  for (const auto& f : fs::recursive_directory_iterator(out()))
    if (f.path() != out() / "anonymous") ADD_FAILURE() << "left behind: " << f.path();
  EXPECT_NE(s->err().find("fuselab: run failed: "), std::string::npos) << s->err();
}

TEST_F(Teach, BadArgumentsExit2WithOneLine) {
  const std::vector<std::vector<std::string>> bad = {
      {kExperiment, "--demo", "medium", "--port", "70000"},
      {kExperiment, "--demo", "medium", "--speed", "0"},
      {kExperiment, "--demo", "medium", "--speed", "nan"},
      {kExperiment, "--demo", "medium", "--duration", "0"},
      {kExperiment, "--demo", "medium", "--duration", "-5"},
      {kExperiment},  // no --demo
      {"--demo", "medium"},  // no experiment
      {kExperiment, "--demo", "nope"},
      {kExperiment, "--demo", "medium", "--teacher", "a b"},
      {kExperiment, "--demo", "medium", "--teacher", std::string(65, 'a')},
      {kExperiment, "--demo", "medium", "--bind", "10.99.99.99"},  // not an address of this namespace
      {kExperiment, "--demo", "medium", "--bind", "no-address"},
      {"config/missing.yaml", "--demo", "medium"},
  };
  for (const auto& args : bad) {
    std::vector<std::string> a = {"teach"};
    a.insert(a.end(), args.begin(), args.end());
    a.insert(a.end(), {"--out", out().string()});
    const Result r = run_fuselab(a, FUSELAB_SOURCE_DIR, tmp_.path(), std::chrono::seconds(60));
    EXPECT_EQ(r.exit_code, 2) << args.back() << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("fuselab: ", 0), 0u) << r.err;
    EXPECT_EQ(r.out, "");
  }
  // a port in use
  auto s = start();
  ASSERT_TRUE(s->ok());
  const Result r = run_fuselab({"teach", kExperiment, "--demo", "medium", "--port", std::to_string(s->port()), "--out", out().string()},
                               FUSELAB_SOURCE_DIR, tmp_.path(), std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--port"), std::string::npos) << r.err;
}


// Standard base64 decoding, for the camera test.
std::string unbase64(const std::string& s) {
  std::string out;
  std::uint32_t bits = 0;
  int n = 0;
  for (const char ch : s) {
    if (ch == '=') break;
    const std::string a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto v = a.find(ch);
    if (v == std::string::npos) return "";
    bits = ((bits << 6) | static_cast<std::uint32_t>(v)) & 0xffffffu;
    n += 6;
    if (n >= 8) {
      n -= 8;
      out += static_cast<char>((bits >> n) & 0xff);
    }
  }
  return out;
}

TEST_F(Teach, WithCameraThePtzViewComesAsPngFramesAtTheCamerasRate) {
  auto s = start({"--camera", "--duration", "1"});
  ASSERT_TRUE(s->ok());
  WsClient c(s->port(), ws(*s));
  const nlohmann::json h = c.next();
  EXPECT_EQ(h["camera"], true);
  c.next();
  c.send(nlohmann::json{{"type", "start"}});
  const RobotConfig rc = load_robot_config(std::string(FUSELAB_SOURCE_DIR) + "/config/pioneer3dx.yaml");
  std::vector<double> times;
  for (nlohmann::json j = c.next(); j.is_object() && j.value("type", "") != "result"; j = c.next()) {
    if (j.value("type", "") != "camera") continue;
    times.push_back(j["t_s"]);
    EXPECT_EQ(j["width"], rc.camera.width);
    EXPECT_EQ(j["height"], rc.camera.height);
    const std::string png = unbase64(j["png"]);
    ASSERT_GT(png.size(), 24u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    const auto be32 = [&](std::size_t at) {
      const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(png[i])); };
      return (byte(at) << 24) | (byte(at + 1) << 16) | (byte(at + 2) << 8) | byte(at + 3);
    };
    EXPECT_EQ(be32(16), rc.camera.width);  // IHDR
    EXPECT_EQ(be32(20), rc.camera.height);
  }
  // one frame per 1 / frame_rate_hz of simulated time over the 1 s drive
  const double period = 1.0 / rc.camera.frame_rate_hz;
  ASSERT_GE(period, rc.physics.control_period_s);  // this test's arithmetic: at most one frame a tick
  ASSERT_EQ(times.size(), static_cast<std::size_t>(std::floor(1.0 / period + 1e-9)));
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], period * static_cast<double>(i + 1), 1e-9);
}


TEST_F(Teach, CompareLaysEveryTrySideBySide) {
  // two teachers' tries into one folder; the validations the session streamed, counted here
  std::map<std::string, int> streamed_successes;
  for (const std::string teacher : {"ada", "bob"}) {
    auto s = start({"--duration", "12", "--teacher", teacher});
    ASSERT_TRUE(s->ok());
    WsClient c(s->port(), ws(*s));
    ASSERT_TRUE(greet(c));
    ASSERT_EQ(drive_to_result(c, teacher == "ada" ? 0.3 : 0.25, 0.0)["try"], 1);
    for (int k = 0; k < 3; ++k) streamed_successes[teacher] += c.next("validation")["success"].get<bool>();
    c.send(nlohmann::json{{"type", "quit"}});
    ASSERT_EQ(s->process().wait(std::chrono::seconds(60)).exit_code, 0);
  }
  const Result r = run_fuselab({"teach", "--compare", out().string()}, FUSELAB_SOURCE_DIR, tmp_.path(), std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = csv_rows(out() / "teachers.csv");
  ASSERT_EQ(rows.size(), 1u + 2 * 4 * 2);  // header, 2 tries × 4 methods × 2 behaviors
  EXPECT_EQ(rows[0], (std::vector<std::string>{"teacher", "demo", "try", "method", "behavior", "weight", "validation_successes",
                                                "validation_runs", "at_bound"}));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    EXPECT_EQ(row[0], i <= 8 ? "ada" : "bob");
    EXPECT_EQ(row[1], "medium");
    EXPECT_EQ(row[2], "1");
    const nlohmann::json o = nlohmann::json::parse(slurp(out() / row[0] / "medium-1" / "outcome.json"));
    const nlohmann::json& w = o["learned"][row[3]]["weights"][row[4]];
    if (w.is_null()) {
      EXPECT_EQ(row[5], "");
    } else {
      EXPECT_EQ(std::stod(row[5]), w.get<double>()) << row[3] << " " << row[4];
    }
    EXPECT_EQ(row[7], "3");  // the three starts, each with an expectation for medium
    const nlohmann::json& bound = o["learned"][row[3]]["at_bound"];
    EXPECT_EQ(row[8], std::find(bound.begin(), bound.end(), row[4]) != bound.end() ? "1" : "0") << row[3] << " " << row[4];
    if (row[3] == "knee") {
      EXPECT_EQ(std::stoi(row[6]), streamed_successes[row[0]]) << row[0];  // the session's own
    }
  }
  const std::string png = slurp(out() / "teachers.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

}  // namespace
}  // namespace fuselab::test
