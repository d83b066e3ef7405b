#include "wbmo/common/data_dir.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wbmo/common/error.h"

namespace wbmo {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Sets WBMO_DATA_DIR for one test and restores the previous state after it.
class DataDirEnv : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = std::getenv("WBMO_DATA_DIR")) saved_ = v, had_ = true;
    unsetenv("WBMO_DATA_DIR");
  }
  void TearDown() override {
    if (had_)
      setenv("WBMO_DATA_DIR", saved_.c_str(), 1);
    else
      unsetenv("WBMO_DATA_DIR");
  }
  std::string saved_;
  bool had_ = false;
};

TEST_F(DataDirEnv, ABuildTreeBinaryFindsTheSourceTreeThroughItsMarkerFile) {
  // The test binary lies in the build folder, which holds wbmo-data-dir (cmake/Install.cmake).
  const auto dir = FindDataDir();
  ASSERT_TRUE(dir.has_value());
  EXPECT_EQ(fs::canonical(*dir), fs::canonical(WBMO_SOURCE_DIR));
  EXPECT_TRUE(fs::exists(DataPath("data/demos/manifest.yaml")));
}

TEST_F(DataDirEnv, WbmoDataDirWinsWhenItIsADataFolder) {
  const fs::path d = fs::temp_directory_path() / "wbmo_data_dir_test";
  fs::create_directories(d / "configs");
  std::ofstream(d / "configs" / "lift_box.yaml") << "# stand-in\n";
  setenv("WBMO_DATA_DIR", d.c_str(), 1);
  EXPECT_EQ(DataDir(), d);
  EXPECT_EQ(DataPath("models/icub"), d / "models" / "icub");
  fs::remove_all(d);
}

TEST_F(DataDirEnv, AWbmoDataDirThatIsNoDataFolderIsAnErrorNamingTheVariable) {
  setenv("WBMO_DATA_DIR", "/nonexistent/wbmo", 1);
  try {
    FindDataDir();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("WBMO_DATA_DIR"));
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/wbmo"));
    EXPECT_THAT(e.what(), HasSubstr("configs/lift_box.yaml"));
  }
}

}  // namespace
}  // namespace wbmo
