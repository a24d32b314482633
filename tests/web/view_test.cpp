// `fuselab view DIR`: a folder served read-only under teach's rules, with listings and no WebSocket.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "web_client.h"

namespace fuselab::test {
namespace {

class View : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(enter_private_network(), "");
    dir_ = tmp_.path() / "run";
    fs::create_directories(dir_ / "snapshots");
    std::ofstream(dir_ / "report.md") << "# report\n";
    std::ofstream(dir_ / "validation.csv") << "a,b\n1,2\n";
    std::ofstream(dir_ / "snapshots" / "x<y>.png") << "png";
    std::ofstream(dir_ / ".hidden.tmp.1") << "half";
    std::ofstream(tmp_.path() / "secret.txt") << "secret";
    fs::create_symlink(tmp_.path() / "secret.txt", dir_ / "link.txt");
    fs::create_directories(tmp_.path() / "cap");
    server_ = std::make_unique<TeachServer>(std::vector<std::string>{dir_.string(), "--port", "0"}, tmp_.path() / "cap", 0, "view");
    ASSERT_TRUE(server_->ok()) << server_->line() << server_->err();
  }
  std::string q() const { return "?token=" + server_->token(); }

  TempDir tmp_;
  fs::path dir_;
  std::unique_ptr<TeachServer> server_;
};

TEST_F(View, ThePageAndTheFolderUnderFiles) {
  const auto root = http_get(server_->port(), "/" + q());
  ASSERT_EQ(root.result_int(), 200u);
  EXPECT_NE(root.body().find("view_app.js"), std::string::npos) << root.body();  // the playback page
  EXPECT_EQ(http_get(server_->port(), "/view_app.js" + q()).result_int(), 200u);
  const auto files = http_get(server_->port(), "/files/" + q());
  ASSERT_EQ(files.result_int(), 200u);
  EXPECT_NE(files.body().find("<a href=\"report.md\">"), std::string::npos) << files.body();
  EXPECT_NE(files.body().find("<a href=\"snapshots/\">"), std::string::npos);
  EXPECT_EQ(files.body().find(".hidden"), std::string::npos);  // temporaries are not listed
  const auto sub = http_get(server_->port(), "/files/snapshots/" + q());
  EXPECT_NE(sub.body().find("x&lt;y&gt;.png"), std::string::npos);  // names escaped
  EXPECT_EQ(sub.body().find("x<y>"), std::string::npos);
  const auto csv = http_get(server_->port(), "/files/validation.csv" + q());
  EXPECT_EQ(csv.body(), "a,b\n1,2\n");
  EXPECT_EQ(std::string(csv[http::field::content_type]), "text/plain; charset=utf-8");
  // the cookie of the first page load carries the token to the page's requests
  const std::string cookie(root[http::field::set_cookie]);
  const std::vector<std::pair<std::string, std::string>> with_cookie{{"Cookie", cookie.substr(0, cookie.find(';'))}};
  EXPECT_EQ(http_get(server_->port(), "/files/report.md", with_cookie).body(), "# report\n");
  EXPECT_EQ(http_get(server_->port(), "/report.md" + q()).result_int(), 404u);  // the folder is under /files/ only
}

TEST_F(View, FolderJsonIndexesTheFolder) {
  const auto r = http_get(server_->port(), "/folder.json" + q());
  ASSERT_EQ(r.result_int(), 200u);
  EXPECT_EQ(std::string(r[http::field::content_type]), "application/json");
  const auto j = nlohmann::json::parse(r.body());
  EXPECT_EQ(j["validation"], "validation.csv");
  EXPECT_EQ(j["runs"], nlohmann::json::array());  // no trajectory or recording here
  EXPECT_EQ(j["files"], "/files/");
}

TEST_F(View, TheSameRulesAsTeach) {
  const int port = server_->port();
  for (const std::string p : {"/", "/files/report.md", "/folder.json", "/view_app.js"}) {
    EXPECT_EQ(http_get(port, p).result_int(), 403u) << p;
    EXPECT_EQ(http_get(port, p + "?token=00000000000000000000000000000000").result_int(), 403u) << p;
    EXPECT_EQ(http_get(port, p + q(), {}, "evil.example:" + std::to_string(port)).result_int(), 403u) << p;
    EXPECT_EQ(http_get(port, p + q(), {{"Origin", "http://evil.example"}}).result_int(), 403u) << p;
  }
  for (const std::string p : {"/files/../secret.txt", "/files/%2e%2e/secret.txt", "/files/snapshots/../../secret.txt",
                              "/files/link.txt", "/files//secret.txt", "/files/snapshots", "/files/snapshots//",
                              "/files/nothing/", "/../secret.txt", "/files", "/files/../view.html"})
    EXPECT_EQ(http_get(port, p + q()).result_int(), 404u) << p;
  EXPECT_EQ(upgrade_status(port, "/ws" + q()), 404u);  // no WebSocket
}

TEST_F(View, SigintExits130) {
  server_->process().send(SIGINT);
  EXPECT_EQ(server_->process().wait(std::chrono::seconds(30)).exit_code, 130);
}

TEST(ViewArguments, ANonFolderOrABadPortExit2WithOneLine) {
  TempDir tmp;
  for (const std::vector<std::string>& args : {std::vector<std::string>{"view", (tmp.path() / "missing").string()},
                                              std::vector<std::string>{"view", tmp.path().string(), "--port", "70000"}}) {
    const Result r = run_fuselab(args, tmp.path(), tmp.path(), std::chrono::seconds(30));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace fuselab::test
