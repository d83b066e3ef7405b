#include "wbmo/promp/promp_io.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wbmo/common/error.h"

namespace wbmo::promp {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path DataDir() { return fs::path(WBMO_SOURCE_DIR) / "tests/data/promp"; }

fs::path TempPath(const std::string& name) {
  return fs::temp_directory_path() / ("wbmo_promp_io_" + std::to_string(::getpid()) + "_" + name);
}

// A demonstration table in the retarget step's format.
Table DemoTable(const std::string& id, double shift, int rows, bool with_extra) {
  Table t;
  t.columns = {"phase", "waist_z", "com_x", "lhand_z"};
  if (with_extra) t.columns.push_back("lhand_y");
  t.data.resize(rows, static_cast<Eigen::Index>(t.columns.size()));
  for (int r = 0; r < rows; ++r) {
    const double z = r / (rows - 1.0);
    t.data(r, 0) = z;
    t.data(r, 1) = 0.5 - 0.2 * std::sin(3.14159 * z) + shift;
    t.data(r, 2) = 0.03 * z + 0.5 * shift;
    t.data(r, 3) = 0.4 - 0.3 * std::sin(3.14159 * z) * (1 + shift);
    if (with_extra) t.data(r, 4) = 0.1;
  }
  t.SetMeta("duration", fmt::format("{}", 3.0 + shift));
  t.SetMeta("id", id);
  t.SetMeta("source", "test");
  return t;
}

ProMP FittedProMP() {
  std::vector<Demonstration> demos;
  const std::vector<std::string> names = {"waist_z", "com_x", "lhand_z"};
  for (int i = 0; i < 4; ++i)
    demos.push_back(ToDemonstration(DemoTable("d", 0.01 * i, 50, false), names));
  return ProMP::Fit(names, demos).Condition({{0.4, 2, 0.21, 1e-7, 0}});
}

TEST(ProMPIo, JsonRoundTripIsExact) {
  const ProMP p = FittedProMP();
  const fs::path file = TempPath("rt.json");
  SaveProMP(file, p);
  const ProMP q = LoadProMP(file);
  EXPECT_EQ(q.names(), p.names());
  EXPECT_EQ(q.basis().size(), p.basis().size());
  EXPECT_EQ(q.basis().width(), p.basis().width());
  EXPECT_EQ(q.mean(), p.mean());
  EXPECT_EQ(q.covariance(), p.covariance());
  EXPECT_EQ(q.sigma_y(), p.sigma_y());
  EXPECT_EQ(q.duration(), p.duration());
  EXPECT_EQ(q.num_demos(), 4);
  // And a second save writes the same bytes.
  const fs::path again = TempPath("rt2.json");
  SaveProMP(again, q);
  std::ifstream a(file), b(again);
  const std::string sa((std::istreambuf_iterator<char>(a)), {}),
      sb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(sa, sb);
}

TEST(ProMPIo, ValidFileLoads) {
  const ProMP p = LoadProMP(DataDir() / "valid.json");
  EXPECT_EQ(p.names(), std::vector<std::string>{"x"});
  EXPECT_EQ(p.num_weights(), 2);
  EXPECT_EQ(p.basis().width(), 0.1);
}

struct Broken {
  const char* file;
  const char* key;
  const char* what;
};

class BrokenFile : public ::testing::TestWithParam<Broken> {};

TEST_P(BrokenFile, GivesClearError) {
  const Broken& c = GetParam();
  const fs::path file = DataDir() / c.file;
  ASSERT_TRUE(fs::exists(file) || std::string(c.what) == "cannot open") << file;
  try {
    LoadProMP(file);
    FAIL() << "no error for " << c.file;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, HasSubstr(file.string())) << msg;
    EXPECT_THAT(msg, HasSubstr(c.key)) << msg;
    EXPECT_THAT(msg, HasSubstr(c.what)) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    ProMPIo, BrokenFile,
    ::testing::Values(Broken{"syntax.json", "", "invalid JSON"},
                      Broken{"not_object.json", "", "expected a JSON object"},
                      Broken{"missing_mu.json", "mu_w", "missing key"},
                      Broken{"missing_basis_width.json", "width", "missing key"},
                      Broken{"wrong_size_mu.json", "mu_w", "expected 2 numbers, got 3"},
                      Broken{"wrong_rows_sigma.json", "sigma_w", "expected 2 rows"},
                      Broken{"wrong_cols_sigma.json", "sigma_w[1]", "expected 2 numbers, got 3"},
                      Broken{"wrong_size_sigma_y.json", "sigma_y", "expected 1 numbers, got 2"},
                      Broken{"non_psd.json", "sigma_w", "not positive semi-definite"},
                      Broken{"asymmetric.json", "sigma_w", "not symmetric"},
                      Broken{"nan_literal.json", "", "invalid JSON"},
                      Broken{"nan_null.json", "mu_w[0]", "expected a finite number, got null"},
                      Broken{"overflow.json", "", "invalid JSON"},
                      Broken{"string_number.json", "duration",
                             "expected a finite number, got string"},
                      Broken{"negative_sigma_y.json", "sigma_y[0]", "variance >= 0"},
                      Broken{"zero_width.json", "basis.width", "width > 0"},
                      Broken{"unknown_key.json", "colour", "unknown key"},
                      Broken{"wrong_format.json", "format", "wbmo-promp"},
                      Broken{"duplicate_names.json", "trajectories[1]", "appears twice"},
                      Broken{"negative_duration.json", "duration", "> 0 s"},
                      Broken{"no_such_file.json", "", "cannot open"}),
    [](const auto& param_info) {
      std::string n = param_info.param.file;
      return n.substr(0, n.find('.'));
    });

// Issue #12: finite is not enough. sigma_w[0][0] = 1e308 used to load, and `promp sample`
// then wrote -nan rows with exit 0.
std::string FromJsonError(const std::string& from, const std::string& to) {
  std::string text = R"({"format": "wbmo-promp", "version": 1, "basis": {"n_bf": 2, "width": 0.1},)"
                     R"( "trajectories": ["x"], "duration": 2, "n_demos": 3, "mu_w": [0.1, 0.2],)"
                     R"( "sigma_w": [[1e-4, 0], [0, 1e-4]], "sigma_y": [1e-6]})";
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    FromJson(nlohmann::json::parse(text), "p.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ProMPIo, ValuesOutsideTheirPlausibleRangeAreRejected) {
  EXPECT_EQ(FromJsonError("[[1e-4, 0]", "[[1e-4, 0]"), "no error");
  EXPECT_THAT(FromJsonError("[[1e-4, 0]", "[[1e308, 0]"),
              HasSubstr("p.json: sigma_w[0][0]: 1e+308 is outside [-10000, 10000]"));
  EXPECT_THAT(FromJsonError("[0, 1e-4]]", "[0, 1e300]]"), HasSubstr("sigma_w[1][1]: 1e+300"));
  EXPECT_THAT(FromJsonError("[0.1, 0.2]", "[1e308, 0.2]"),
              HasSubstr("p.json: mu_w[0]: 1e+308 is outside [-1000, 1000]"));
  EXPECT_THAT(FromJsonError("[1e-6]", "[1e308]"), HasSubstr("p.json: sigma_y[0]: 1e+308 is"));
  EXPECT_THAT(FromJsonError("\"duration\": 2", "\"duration\": 1e308"),
              HasSubstr("p.json: duration: expected > 0 s and <= 3600 s, got 1e+308"));
  EXPECT_THAT(FromJsonError("\"width\": 0.1", "\"width\": 1e308"),
              HasSubstr("p.json: basis.width: expected a width > 0 and <= 10, got 1e+308"));
  EXPECT_THAT(FromJsonError("\"n_demos\": 3", "\"n_demos\": 1000000000000"),
              HasSubstr("p.json: n_demos: expected 0..1000000, got 1000000000000"));
  // A negative variance on the diagonal is named as such (not only "not PSD").
  EXPECT_THAT(FromJsonError("[0, 1e-4]]", "[0, -1e-4]]"),
              HasSubstr("p.json: sigma_w[1][1]: a variance must be >= 0, got -0.0001"));
}

TEST(ProMPIo, DemonstrationsShareTrajectories) {
  std::vector<fs::path> files;
  for (int i = 0; i < 3; ++i) {
    files.push_back(TempPath(fmt::format("demo{}.csv", i)));
    WriteCsv(files.back(), DemoTable(fmt::format("r{}", i), 0.01 * i, 40 + i, i == 1));
  }
  const DemonstrationSet all = LoadDemonstrations(files);
  EXPECT_EQ(all.names, (std::vector<std::string>{"waist_z", "com_x", "lhand_z"}));
  ASSERT_EQ(all.demos.size(), 3u);
  EXPECT_EQ(all.demos[1].id, "r1");
  EXPECT_EQ(all.demos[2].phase.size(), 42);
  EXPECT_DOUBLE_EQ(all.demos[2].duration, 3.02);
  EXPECT_EQ(all.demos[0].values.col(1), ReadCsv(files[0]).Column("com_x"));
  const DemonstrationSet some = LoadDemonstrations(files, {"lhand_z", "waist_z"});
  EXPECT_EQ(some.demos[0].values.col(0), ReadCsv(files[0]).Column("lhand_z"));
  try {
    LoadDemonstrations(files, {"lhand_y"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(files[0].string()));
    EXPECT_THAT(e.what(), HasSubstr("lhand_y"));
  }
}

TEST(ProMPIo, DemonstrationErrorsNameFileAndKey) {
  Table t = DemoTable("x", 0, 10, false);
  t.meta.clear();
  const fs::path no_duration = TempPath("noduration.csv");
  WriteCsv(no_duration, t);
  try {
    LoadDemonstrations({no_duration});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(no_duration.string()));
    EXPECT_THAT(e.what(), HasSubstr("duration"));
  }
  t = DemoTable("x", 0, 10, false);
  t.data(4, 0) = 0.1;
  const fs::path backwards = TempPath("backwards.csv");
  WriteCsv(backwards, t);
  try {
    LoadDemonstrations({backwards});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(backwards.string() + ": phase: row 5"));
  }
  Table only_phase;
  only_phase.columns = {"phase", "time"};
  only_phase.data = Mat::Zero(2, 2);
  only_phase.data(1, 0) = 1;
  only_phase.SetMeta("duration", "1");
  const fs::path empty = TempPath("onlyphase.csv");
  WriteCsv(empty, only_phase);
  EXPECT_THROW(LoadDemonstrations({empty}), Error);
}

TEST(ProMPIo, ParsesViaPoints) {
  const ProMP p = FittedProMP();
  auto v = ParseViaPoints("z=0.5,lhand_z=0.25,var=1e-6", p);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].z, 0.5);
  EXPECT_EQ(v[0].trajectory, 2);
  EXPECT_EQ(v[0].value, 0.25);
  EXPECT_EQ(v[0].variance, 1e-6);
  EXPECT_EQ(v[0].derivative, 0);
  v = ParseViaPoints("lhand_z.vel=0, z=1, com_x=0.02", p);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].derivative, 1);
  EXPECT_EQ(v[1].trajectory, 1);
  EXPECT_EQ(v[1].variance, 1e-6);  // default
  for (const char* bad : {"lhand_z=0.2", "z=0.5", "z=2,lhand_z=0", "z=0.5,hand=1",
                          "z=0.5,lhand_z=abc", "z=0.5,,lhand_z=1", "z=0.5,var=-1,lhand_z=0"}) {
    try {
      ParseViaPoints(bad, p);
      FAIL() << bad;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("via-point '") + bad + "'"));
    }
  }
}

}  // namespace
}  // namespace wbmo::promp
