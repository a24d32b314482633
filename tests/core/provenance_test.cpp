// The provenance object: the inputs' hash is FNV-1a 64 over each input's name then its bytes
// (computed here by hand), and it changes with one byte of an input; write_json's exact text.
#include "core/provenance.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/files.h"

namespace fuselab {
namespace {

std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

struct TempDir {
  std::filesystem::path p = std::filesystem::temp_directory_path() / ("fuselab_prov_" + std::to_string(::getpid()));
  TempDir() { std::filesystem::create_directories(p); }
  ~TempDir() { std::filesystem::remove_all(p); }
};

TEST(Provenance, HashesEachInputsNameThenItsBytes) {
  TempDir d;
  const std::string a = (d.p / "a.yaml").string(), b = (d.p / "b.sdf").string();
  std::ofstream(a) << "seed: 3\n";
  std::ofstream(b) << "<sdf/>";
  const nlohmann::json j = provenance({a, b}, 7);
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["inputs"], nlohmann::json::array({a, b}));
  EXPECT_EQ(j["fuselab_version"], fuselab_version());
  EXPECT_EQ(j["commit"], fuselab_commit());
  EXPECT_EQ(j["inputs_hash"], fnv1a_hex(a + "seed: 3\n" + b + "<sdf/>"));
  EXPECT_EQ(j.size(), 5u);

  std::ofstream(b) << "<sdf/ >";
  EXPECT_NE(provenance({a, b}, 7)["inputs_hash"], j["inputs_hash"]);
  EXPECT_EQ(provenance({}, 1)["inputs_hash"], fnv1a_hex(""));
}

TEST(WriteJson, TwoSpaceIndentAndATrailingNewlineWithNoTemporaryLeft) {
  TempDir d;
  const std::string f = (d.p / "out.json").string();
  write_json(f, {{"b", 1}, {"a", {1.5, true}}});
  EXPECT_EQ(read_file(f), "{\n  \"a\": [\n    1.5,\n    true\n  ],\n  \"b\": 1\n}\n");
  for (const auto& e : std::filesystem::directory_iterator(d.p)) EXPECT_EQ(e.path().filename(), "out.json");
}

}  // namespace
}  // namespace fuselab
