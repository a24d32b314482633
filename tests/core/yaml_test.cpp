// YamlMap (core/yaml.h): values are read into config fields with their defaults kept when absent, and
// every schema error (unknown key, out-of-range value, wrong type) is an InputError at the line of the
// offending key or value. Each YAML text below puts the bad entry on a line counted by hand.
#include "core/yaml.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/angles.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

YAML::Node yaml(const std::string& text) { return load_yaml_string(text, "c.yaml"); }

TEST(YamlMap, ReadsValuesAndKeepsDefaults) {
  YamlMap m(yaml("rate_hz: 10\nsamples: 181\nname: laser\non: yes\nseed: 12345678901\nlist: [1, 2.5, -3]\nfov_deg: 90\n"),
            "c.yaml");
  double rate = 1.0, range = 8.0, fov = 0.0, absent_deg = 0.25;
  int samples = 0;
  std::string name;
  bool on = false;
  unsigned long long seed = 0;
  std::vector<double> list;
  m.get("rate_hz", rate, 0.0, 100.0);
  m.get("range_m", range);  // absent: the default stays
  m.get("samples", samples, 1, 1000);
  m.get("name", name);
  m.get("on", on);
  m.get("seed", seed);
  m.get("list", list);
  m.get_deg("fov_deg", fov);
  m.get_deg("tilt_deg", absent_deg);
  EXPECT_NO_THROW(m.finish());
  EXPECT_EQ(rate, 10.0);
  EXPECT_EQ(range, 8.0);
  EXPECT_EQ(samples, 181);
  EXPECT_EQ(name, "laser");
  EXPECT_TRUE(on);
  EXPECT_EQ(seed, 12345678901ull);
  EXPECT_EQ(list, (std::vector<double>{1.0, 2.5, -3.0}));
  EXPECT_DOUBLE_EQ(fov, kPi / 2);
  EXPECT_EQ(absent_deg, 0.25);
  EXPECT_TRUE(m.has("rate_hz"));
  EXPECT_FALSE(m.has("range_m"));
}

TEST(YamlMap, AbsentOrNullNodeKeepsEveryDefault) {
  YamlMap m(YAML::Node(), "c.yaml");
  double v = 3.0;
  m.get("x", v);
  EXPECT_EQ(v, 3.0);
  EXPECT_NO_THROW(m.finish());
  YamlMap n(yaml("sub:\n")["sub"], "c.yaml", "sub");
  n.get("x", v);
  EXPECT_EQ(v, 3.0);
  EXPECT_NO_THROW(n.finish());
}

TEST(YamlMap, UnknownKeyIsReportedAtItsLine) {
  // line 1 rate_hz, 2 samples, 3 the misspelt key
  YamlMap m(yaml("rate_hz: 10\nsamples: 5\nrate_hzz: 3\n"), "c.yaml");
  double rate = 0;
  int samples = 0;
  m.get("rate_hz", rate);
  m.get("samples", samples);
  EXPECT_INPUT_ERROR(m.finish(), "c.yaml", 3, "unknown key 'rate_hzz'");
}

TEST(YamlMap, NestedUnknownKeyNamesTheFieldPath) {
  // line 1 "sensors:", 2 "  laser:", 3 samples, 4 blank, 5 the unknown key
  const YAML::Node root = yaml("sensors:\n  laser:\n    samples: 181\n\n    fov_degs: 180\n");
  YamlMap m(root["sensors"]["laser"], "c.yaml", "sensors.laser");
  int samples = 0;
  m.get("samples", samples);
  EXPECT_INPUT_ERROR(m.finish(), "c.yaml", 5, "unknown key 'sensors.laser.fov_degs'");
}

TEST(YamlMap, OutOfRangeValuesAreReportedAtTheValuesLine) {
  YamlMap m(yaml("# comment\nrate_hz: 10\n\nsamples: 0\nnoise: -1\nfov_deg: 400\n"), "c.yaml", "laser");
  double rate = 0, noise = 0, fov = 0;
  int samples = 1;
  m.get("rate_hz", rate, 0.0, 100.0);
  EXPECT_EQ(rate, 10.0);
  EXPECT_INPUT_ERROR(m.get("samples", samples, 1, 1000), "c.yaml", 4, "laser.samples: must be in [1, 1000], got 0");
  EXPECT_EQ(samples, 1);  // unchanged on error
  EXPECT_INPUT_ERROR(m.get("noise", noise, 0.0, 1.0), "c.yaml", 5, "laser.noise: must be in [0, 1], got -1");
  EXPECT_INPUT_ERROR(m.get_deg("fov_deg", fov, 0.0, 360.0), "c.yaml", 6, "laser.fov_deg: must be in [0, 360], got 400");
}

TEST(YamlMap, WrongTypesAreReportedAtTheValuesLine) {
  const std::string text =
      "a: fast\n"         // 1: not a number
      "b: [1, 2]\n"       // 2: a list for a single value
      "c: 1.5\n"          // 3: not a whole number
      "d: maybe\n"        // 4: not a bool
      "e: -4\n"           // 5: negative for an unsigned
      "f: 3\n"            // 6: a scalar for a list
      "g:\n"              // 7
      "  - 1\n"           // 8
      "  - x\n"           // 9: a non-number in a list
      "h: {k: 1}\n"       // 10: a map for a string
      "i: nan\n"          // 11: not finite
      "j:\n";             // 12: null for a number: the key's line
  YamlMap m(yaml(text), "c.yaml");
  double d = 0;
  int n = 0;
  bool flag = false;
  unsigned long long u = 0;
  std::vector<double> list;
  std::string s;
  EXPECT_INPUT_ERROR(m.get("a", d), "c.yaml", 1, "a: expected a finite number, got 'fast'");
  EXPECT_INPUT_ERROR(m.get("b", d), "c.yaml", 2, "b: expected a single value");
  EXPECT_INPUT_ERROR(m.get("c", n), "c.yaml", 3, "c: expected a whole number, got '1.5'");
  EXPECT_INPUT_ERROR(m.get("d", flag), "c.yaml", 4, "d: expected true or false, got 'maybe'");
  EXPECT_INPUT_ERROR(m.get("e", u), "c.yaml", 5, "e: expected a whole number ≥ 0, got '-4'");
  EXPECT_INPUT_ERROR(m.get("f", list), "c.yaml", 6, "f: expected a list of numbers");
  EXPECT_INPUT_ERROR(m.get("g", list), "c.yaml", 9, "g: expected a finite number in the list");
  EXPECT_INPUT_ERROR(m.get("h", s), "c.yaml", 10, "h: expected a single value");
  EXPECT_INPUT_ERROR(m.get("i", d), "c.yaml", 11, "i: expected a finite number, got 'nan'");
  EXPECT_INPUT_ERROR(m.get("j", d), "c.yaml", 12, "j: expected a single value");
  EXPECT_NO_THROW(m.finish());  // every key was asked for
}

TEST(YamlMap, NotAMapIsAnErrorAtItsLine) {
  const YAML::Node root = yaml("name: x\nlaser:\n  - 1\n  - 2\n");
  EXPECT_INPUT_ERROR(YamlMap(root["laser"], "c.yaml", "laser"), "c.yaml", 3, "laser: expected a map of keys");
  EXPECT_INPUT_ERROR(YamlMap(yaml("- a\n- b\n"), "c.yaml"), "c.yaml", 1, "document: expected a map of keys");
}

TEST(YamlMap, ErrorAtAKeyNamesTheField) {
  YamlMap m(yaml("x: 1\n\ny: 2\n"), "c.yaml", "robot");
  EXPECT_EQ(m.field("y"), "robot.y");
  const InputError e = m.error("y", "too big");
  EXPECT_EQ(e.file(), "c.yaml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(std::string(e.what()), "c.yaml:3: robot.y: too big");
  EXPECT_EQ(m.error("absent", "missing").line(), 1);  // the map's own line
}

TEST(LoadYaml, SyntaxErrorsAndMissingFilesAreInputErrors) {
  try {
    load_yaml_string("a: 1\nb: [1, 2\nc: 3\n", "s.yaml");
    ADD_FAILURE() << "unclosed list accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "s.yaml");
    EXPECT_GE(e.line(), 2) << e.what();  // the list opens on line 2; the parser notices at or after it
    EXPECT_LE(e.line(), 4) << e.what();
    EXPECT_EQ(e.message().rfind("YAML syntax: ", 0), 0u) << e.what();
  }
  EXPECT_INPUT_ERROR(load_yaml_file("/nonexistent/fuselab/c.yaml"), "/nonexistent/fuselab/c.yaml", 0, "cannot read file");
}

}  // namespace
}  // namespace fuselab
