// The request rules of web/http_guard.h, as plain functions: token, Host/Origin, static files.
#include "web/http_guard.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "app/fuselab_process.h"

namespace fuselab::web {
namespace {

namespace fs = std::filesystem;

TEST(Token, Is32LowercaseHexDigitsAndFreshEachTime) {
  std::set<std::string> seen;
  for (int i = 0; i < 50; ++i) {
    const std::string t = make_token();
    EXPECT_TRUE(std::regex_match(t, std::regex("[0-9a-f]{32}"))) << t;
    seen.insert(t);
  }
  EXPECT_EQ(seen.size(), 50u);  // 128 random bits: a repeat would be a broken source
}

TEST(Token, FromTheQueryOrElseTheCookie) {
  const std::string t = "0123456789abcdef0123456789abcdef";
  EXPECT_TRUE(token_ok("/?token=" + t, "", t, 8765));
  EXPECT_TRUE(token_ok("/app.js?x=1&token=" + t, "", t, 8765));
  EXPECT_TRUE(token_ok("/app.js", "a=b; fuselab_token_8765=" + t, t, 8765));
  EXPECT_FALSE(token_ok("/app.js", "fuselab_token_8766=" + t, t, 8765));  // another port's cookie
  EXPECT_FALSE(token_ok("/", "", t, 8765));
  EXPECT_FALSE(token_ok("/?token=", "", t, 8765));
  EXPECT_FALSE(token_ok("/?token=" + t.substr(0, 31), "", t, 8765));
  EXPECT_FALSE(token_ok("/?token=" + t + "0", "", t, 8765));
  // a wrong query token is not rescued by a right cookie: the query speaks first
  EXPECT_FALSE(token_ok("/?token=ffffffffffffffffffffffffffffffff", "fuselab_token_8765=" + t, t, 8765));
  EXPECT_FALSE(token_ok("/?token=", "", "", 8765));  // an empty token never matches
}

TEST(Token, QueryAndCookieParsing) {
  EXPECT_EQ(query_value("/ws?token=abc&b=2", "token").value(), "abc");
  EXPECT_EQ(query_value("/ws?a=1&token=abc", "token").value(), "abc");
  EXPECT_FALSE(query_value("/ws?tokens=abc", "token"));
  EXPECT_FALSE(query_value("/ws", "token"));
  EXPECT_EQ(cookie_value("x=1;  fuselab_token_1=zz ; y=2", "fuselab_token_1").value(), "zz ");
  EXPECT_FALSE(cookie_value("xfuselab_token_1=zz", "fuselab_token_1"));
  EXPECT_EQ(token_cookie_name(8765), "fuselab_token_8765");
}

TEST(HostAndOrigin, OnlyThisServerByAddressOrLocalhost) {
  EXPECT_TRUE(host_ok("127.0.0.1:8765", "127.0.0.1", 8765));
  EXPECT_TRUE(host_ok("localhost:8765", "127.0.0.1", 8765));
  EXPECT_TRUE(host_ok("LOCALHOST:8765", "127.0.0.1", 8765));
  EXPECT_FALSE(host_ok("127.0.0.1:8766", "127.0.0.1", 8765));
  EXPECT_FALSE(host_ok("127.0.0.1", "127.0.0.1", 8765));
  EXPECT_FALSE(host_ok("evil.example:8765", "127.0.0.1", 8765));  // DNS rebinding
  EXPECT_FALSE(host_ok("", "127.0.0.1", 8765));
  EXPECT_TRUE(host_ok("192.168.1.5:80", "192.168.1.5", 80));
  EXPECT_TRUE(host_ok("[::1]:80", "::1", 80));
  EXPECT_TRUE(origin_ok("", "127.0.0.1", 8765));
  EXPECT_TRUE(origin_ok("http://127.0.0.1:8765", "127.0.0.1", 8765));
  EXPECT_TRUE(origin_ok("http://localhost:8765", "127.0.0.1", 8765));
  EXPECT_FALSE(origin_ok("https://127.0.0.1:8765", "127.0.0.1", 8765));
  EXPECT_FALSE(origin_ok("http://evil.example", "127.0.0.1", 8765));
  EXPECT_FALSE(origin_ok("null", "127.0.0.1", 8765));
  EXPECT_FALSE(origin_ok("http://127.0.0.1:8765.evil.example", "127.0.0.1", 8765));
}

class StaticFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = tmp_.path() / "page";
    fs::create_directories(root_ / "sub");
    std::ofstream(root_ / "index.html") << "<html>";
    std::ofstream(root_ / "sub" / "a.js") << "1";
    std::ofstream(tmp_.path() / "secret.txt") << "secret";
    fs::create_symlink(tmp_.path() / "secret.txt", root_ / "out.txt");
    fs::create_directory_symlink(tmp_.path(), root_ / "up");
    fs::create_symlink(root_ / "sub" / "a.js", root_ / "in.js");
  }
  test::TempDir tmp_;
  fs::path root_;
};

TEST_F(StaticFiles, ServesFilesOfThePageFolder) {
  EXPECT_EQ(static_file(root_, "/").value(), fs::canonical(root_ / "index.html"));
  EXPECT_EQ(static_file(root_, "/sub/a.js").value(), fs::canonical(root_ / "sub" / "a.js"));
  EXPECT_EQ(static_file(root_, "/in.js").value(), fs::canonical(root_ / "sub" / "a.js"));  // a link inside stays inside
}

TEST_F(StaticFiles, RefusesEveryWayOut) {
  for (const std::string p : {"/../secret.txt", "/sub/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E/secret.txt",
                              "/..%2fsecret.txt", "/sub%2f..%2f..%2fsecret.txt", "//etc/passwd", "/./index.html",
                              "/sub/..", "/..", "\\..\\secret.txt", "/sub\\a.js", "etc/passwd", "", "/out.txt",
                              "/up/secret.txt", "/sub", "/missing.html", "/sub/"})
    EXPECT_FALSE(static_file(root_, p)) << p;
  EXPECT_FALSE(static_file(tmp_.path() / "nowhere", "/"));
}

TEST_F(StaticFiles, ViewNamesFoldersByATrailingSlashAndStaysInside) {
  EXPECT_EQ(static_entry(root_, "/").value(), fs::canonical(root_));
  EXPECT_EQ(static_entry(root_, "/sub/").value(), fs::canonical(root_ / "sub"));
  EXPECT_EQ(static_entry(root_, "/sub/a.js").value(), fs::canonical(root_ / "sub" / "a.js"));
  for (const std::string p : {"/sub", "/up/", "/sub//", "/../", "/%2e%2e/", "//", "/out.txt", "/index.html/"})
    EXPECT_FALSE(static_entry(root_, p)) << p;
  const std::string listing = folder_listing(root_, "/");
  EXPECT_NE(listing.find("<a href=\"sub/\">sub/</a>"), std::string::npos) << listing;
  EXPECT_NE(listing.find("<a href=\"index.html\">"), std::string::npos);
}

TEST(ContentType, ByExtension) {
  EXPECT_EQ(content_type("a/index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(content_type("x.JS"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type("s.css"), "text/css; charset=utf-8");
  EXPECT_EQ(content_type("p.png"), "image/png");
  EXPECT_EQ(content_type("blob"), "application/octet-stream");
}

}  // namespace
}  // namespace fuselab::web
