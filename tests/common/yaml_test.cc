#include "wbmo/common/yaml.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.h"

#include "wbmo/common/rng.h"

namespace wbmo {
namespace {

using ::testing::HasSubstr;

TEST(YamlMap, ReadsScalarsListsAndMaps) {
  auto y = YamlMap::LoadString("a: 1.5\nb: [1, 2, 3]\nc: {d: hello}\ne: true\n", "t.yaml");
  EXPECT_DOUBLE_EQ(y.Get<double>("a"), 1.5);
  EXPECT_EQ(y.GetList<int>("b", 3), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(y.Map("c").Get<std::string>("d"), "hello");
  EXPECT_TRUE(y.Get<bool>("e"));
  EXPECT_EQ(y.Get<int>("missing", 7), 7);
  EXPECT_NO_THROW(y.Finish());
}

TEST(YamlMap, ErrorsNameFileLineAndKeyPath) {
  auto y = YamlMap::LoadString("a: 1\nc:\n  d: x\n  z: 2\n", "cfg.yaml");
  EXPECT_THAT(ErrorOf([&] { y.Map("c").Get<double>("d"); }),
              HasSubstr("cfg.yaml:3: c.d: expected a number"));
  EXPECT_THAT(ErrorOf([&] { y.Get<double>("nope"); }), HasSubstr("nope: required key is missing"));
  EXPECT_THAT(ErrorOf([&] { y.GetInRange("a", 2, 3); }), HasSubstr("outside [2, 3]"));
  EXPECT_THAT(ErrorOf([&] { y.GetList<double>("a"); }), HasSubstr("expected a list"));
}

TEST(YamlMap, AListAsAKeyIsAnErrorNamingTheLine) {
  // Found by the lift_box_config fuzzer: `[arm, trunk]: hands` escaped as a raw yaml-cpp
  // "bad conversion" naming no file (tests/data/fuzz_regressions/lift_box_config/).
  auto y = YamlMap::LoadString("chains:\n  waist: [leg]\n  [arm, trunk]: hands\n", "cfg.yaml");
  const YamlMap chains = y.Map("chains");
  try {
    chains.Keys();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cfg.yaml:3: chains: a key must be a plain name"));
  }
}

TEST(YamlMap, FinishRejectsUnknownKeys) {
  auto y = YamlMap::LoadString("a: 1\ntypo: 2\n", "cfg.yaml");
  y.Get<double>("a");
  EXPECT_THAT(ErrorOf([&] { y.Finish(); }), HasSubstr("cfg.yaml:2: typo: unknown key"));
}

TEST(YamlMap, SyntaxErrorsNameTheLine) {
  EXPECT_THAT(ErrorOf([] { YamlMap::LoadString("a: 1\nb: [1, 2\n", "bad.yaml"); }),
              HasSubstr("bad.yaml:"));
  EXPECT_THAT(ErrorOf([] { YamlMap::LoadString("- 1\n- 2\n", "list.yaml"); }),
              HasSubstr("expected a YAML mapping"));
  EXPECT_THAT(ErrorOf([] { YamlMap::LoadFile("/nonexistent/x.yaml"); }),
              HasSubstr("cannot open file"));
}

TEST(YamlMap, RejectsNonFiniteNumbers) {
  auto y = YamlMap::LoadString("a: .nan\nb: .inf\n", "cfg.yaml");
  EXPECT_THAT(ErrorOf([&] { y.Get<double>("a"); }), HasSubstr("expected a number"));
  EXPECT_THAT(ErrorOf([&] { y.Get<double>("b"); }), HasSubstr("expected a number"));
}

// Issue #12: the first of two equal keys used to win silently, in every config loader.
TEST(YamlMap, RejectsDuplicateKeysNamingBothLines) {
  EXPECT_THAT(ErrorOf([] { YamlMap::LoadString("a: 1\nb: 2\na: 3\n", "dup.yaml"); }),
              HasSubstr("dup.yaml:3: a: duplicate key (first at line 1)"));
  EXPECT_THAT(ErrorOf([] {
                YamlMap::LoadString("rollout:\n  duration: 4.0\n  hold: 1\n  duration: 40\n",
                                    "cfg.yaml");
              }),
              HasSubstr("cfg.yaml:4: rollout.duration: duplicate key (first at line 2)"));
  // Inside a flow mapping inside a list.
  EXPECT_THAT(ErrorOf([] {
                YamlMap::LoadString(
                    "algos:\n  - {name: ags}\n  - {name: x, budget: 1, budget: 2}\n", "a.yaml");
              }),
              HasSubstr("a.yaml:3: algos[1].budget: duplicate key (first at line 3)"));
  // Equal keys in different mappings are fine.
  EXPECT_NO_THROW(YamlMap::LoadString("a: {x: 1}\nb: {x: 2}\n", "ok.yaml"));
}

TEST(YamlMap, DeepNestingNamesFileAndSaysWhy) {
  const std::string deep = "a: " + std::string(5000, '[') + std::string(5000, ']') + "\n";
  const std::string err = ErrorOf([&] { YamlMap::LoadString(deep, "deep.yaml"); });
  EXPECT_THAT(err, HasSubstr("deep.yaml:1: "));
  EXPECT_THAT(err, HasSubstr("nested deeper than"));
  EXPECT_THAT(err, ::testing::Not(HasSubstr("bad file")));
}

TEST(YamlMap, ADirectoryOrAnEmptyFileIsNamedAsSuch) {
  const std::string dir = ::testing::TempDir();
  EXPECT_THAT(ErrorOf([&] { YamlMap::LoadFile(dir); }),
              HasSubstr(": is a directory, expected a YAML file"));
  EXPECT_THAT(ErrorOf([] { YamlMap::LoadString("", "empty.yaml"); }),
              HasSubstr("empty.yaml:1: empty file: expected a YAML mapping"));
  EXPECT_THAT(ErrorOf([] { YamlMap::LoadString("\n- 1\n", "list.yaml"); }),
              HasSubstr("list.yaml:2: expected a YAML mapping at the top level, got a list"));
}

TEST(YamlMap, LoadReferencedNamesTheKeyOfAMissingOrDirectoryPath) {
  const std::string dir = ::testing::TempDir();
  auto y = YamlMap::LoadString("base: " + dir + "\nother: /nonexistent/b.yaml\n", "v.yaml");
  EXPECT_THAT(
      ErrorOf([&] { y.LoadReferenced("base"); }),
      HasSubstr("v.yaml:1: base: '" + std::filesystem::path(dir).lexically_normal().string() +
                "' is a directory, expected a YAML file"));
  EXPECT_THAT(ErrorOf([&] { y.LoadReferenced("other"); }),
              HasSubstr("v.yaml:2: other: cannot open '/nonexistent/b.yaml'"));
}

TEST(YamlMap, GetInputPathNamesTheKeyOfAMissingOrWrongKindOfPath) {
  const std::string dir = std::filesystem::path(::testing::TempDir()).lexically_normal().string();
  const std::string file = (std::filesystem::path(dir) / "wbmo_yaml_input_path.yaml").string();
  std::ofstream(file) << "a: 1\n";
  auto y = YamlMap::LoadString("d: " + dir + "\nf: " + file + "\nmissing: /nonexistent/m.yaml\n",
                               "c.yaml");
  using Kind = YamlMap::PathKind;
  EXPECT_EQ(y.GetInputPath("f", Kind::kFile), file);
  EXPECT_EQ(y.GetInputPath("d", Kind::kFileOrDirectory), dir);
  EXPECT_THAT(ErrorOf([&] { y.GetInputPath("d", Kind::kFile); }),
              HasSubstr("c.yaml:1: d: '" + dir + "' is a directory, expected a file"));
  EXPECT_THAT(ErrorOf([&] { y.GetInputPath("f", Kind::kDirectory); }),
              HasSubstr("c.yaml:2: f: '" + file + "' is not a directory"));
  EXPECT_THAT(ErrorOf([&] { y.GetInputPath("missing", Kind::kFileOrDirectory); }),
              HasSubstr("c.yaml:3: missing: '/nonexistent/m.yaml' does not exist"));
}

TEST(Rng, SameSeedSameNumbersAndNormalMoments) {
  Rng a(42), b(42), c(43);
  double sum = 0, sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    sum += x;
    sq += x * x;
  }
  EXPECT_NE(a.Uniform(), c.Uniform());
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sq / n, 1.0, 0.01);
}

}  // namespace
}  // namespace wbmo
