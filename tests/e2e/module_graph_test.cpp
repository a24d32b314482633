// The module graph of docs/architecture.md, checked on the source tree: no file of src/M includes a
// module M may not include (nothing includes upward, so no include cycle between modules), and the
// CMake link graph (fuselab_module(NAME DEPS...)) reaches every module M includes and links nothing
// M may not include.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
const fs::path kSource = FUSELAB_SOURCE_DIR;

// docs/architecture.md, "Modules and their dependency direction": the modules each may include
// (directly or not). learning and plot depend on core only.
const std::map<std::string, std::set<std::string>>& may_include() {
  static const std::map<std::string, std::set<std::string>> m = [] {
    std::map<std::string, std::set<std::string>> g;
    g["core"] = {};
    g["world"] = {"core"};
    g["robot"] = g["render"] = {"world", "core"};
    g["sensors"] = {"robot", "render", "world", "core"};
    g["behaviors"] = g["demo"] = {"sensors", "robot", "render", "world", "core"};
    g["learning"] = {"core"};
    g["sim"] = {"demo", "learning", "behaviors", "sensors", "robot", "render", "world", "core"};
    g["parallel"] = {"core"};
    g["plot"] = {"core"};
    g["experiment"] = g["sim"];
    g["experiment"].insert({"sim", "parallel", "plot"});
    g["bench"] = g["experiment"];
    g["bench"].insert("experiment");
    // web (fuselab teach) sits on the top floor beside app: it uses experiment and what that uses
    g["web"] = g["experiment"];
    g["web"].insert("experiment");
    // python (`import fuselab`) sits on the top floor too: it binds experiment and what that uses
    g["python"] = g["experiment"];
    g["python"].insert("experiment");
    g["app"] = g["bench"];
    g["app"].insert({"bench", "web"});
    return g;
  }();
  return m;
}

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(ModuleGraph, EverySourceFolderIsADocumentedModule) {
  for (const auto& e : fs::directory_iterator(kSource / "src")) {
    if (e.is_directory()) {
      EXPECT_EQ(may_include().count(e.path().filename().string()), 1u) << e.path();
    }
  }
}

TEST(ModuleGraph, NoModuleIncludesOneItMayNot) {
  const std::regex inc(R"(#include\s+"([a-z_]+)/[^"]+")");
  int checked = 0;
  for (const auto& [module, allowed] : may_include()) {
    const fs::path dir = kSource / "src" / module;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string text = read(e.path());
      for (std::sregex_iterator it(text.begin(), text.end(), inc), end; it != end; ++it) {
        const std::string to = (*it)[1];
        if (to == module || !may_include().count(to)) continue;  // itself, or a library's header
        ++checked;
        EXPECT_EQ(allowed.count(to), 1u) << e.path().lexically_relative(kSource) << " includes " << to << "/";
      }
    }
  }
  EXPECT_GT(checked, 100);  // the scan found the includes
}

TEST(ModuleGraph, TheLinkGraphReachesWhatEachModuleIncludesAndNothingAbove) {
  const std::string cmake = read(kSource / "CMakeLists.txt");
  std::map<std::string, std::set<std::string>> links;
  const std::regex mod(R"(fuselab_module\((\w+)([^)]*)\))"), dep(R"(fuselab_(\w+))");
  for (std::sregex_iterator it(cmake.begin(), cmake.end(), mod), end; it != end; ++it) {
    const std::string name = (*it)[1], deps = std::regex_replace(std::string((*it)[2]), std::regex(R"(TARGET\s+\w+)"), "");
    if (name == "name" || name == "NAME") continue;  // the function's own definition and its comment
    links[name];
    for (std::sregex_iterator d(deps.begin(), deps.end(), dep); d != end; ++d) links[name].insert((*d)[1]);
  }
  ASSERT_GE(links.size(), 10u);
  auto reach = [&](const std::string& m) {
    std::set<std::string> seen;
    std::vector<std::string> todo{m};
    while (!todo.empty()) {
      const std::string x = todo.back();
      todo.pop_back();
      for (const auto& y : links[x])
        if (seen.insert(y).second) todo.push_back(y);
    }
    return seen;
  };
  const std::regex inc(R"(#include\s+"([a-z_]+)/[^"]+")");
  for (const auto& [module, deps] : links) {
    ASSERT_EQ(may_include().count(module), 1u) << module;
    for (const auto& d : deps) EXPECT_EQ(may_include().at(module).count(d), 1u) << module << " links " << d;
    const std::set<std::string> reached = reach(module);
    for (const auto& e : fs::directory_iterator(kSource / "src" / module)) {
      const std::string text = read(e.path());
      for (std::sregex_iterator it(text.begin(), text.end(), inc), end; it != end; ++it) {
        const std::string to = (*it)[1];
        if (to == module || !may_include().count(to)) continue;
        EXPECT_EQ(reached.count(to), 1u) << e.path().lexically_relative(kSource) << " includes " << to << "/ but " << module
                                         << " does not link it";
      }
    }
  }
}

}  // namespace
