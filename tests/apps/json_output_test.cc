// Issue #12: a name read from a file that is not valid UTF-8 made every --json output throw
// nlohmann's type_error.316 (exit 1, a raw library message). Invalid bytes now become U+FFFD
// and the output stays valid JSON.
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace {

TEST(JsonOutput, InvalidUtf8InANameIsReplacedAndTheOutputParses) {
  // BVH names are bytes as they are (an MVNX is decoded by its declared encoding, and bytes
  // that are not UTF-8 in a UTF-8 MVNX are an error: tests/mocap/broken_files_test.cc).
  std::string bvh =
      wbmo::test::ReadFile(std::string(WBMO_SOURCE_DIR) + "/tests/data/mocap/tiny.bvh");
  // The joint "Arm" becomes "A\xff\xferm" (Latin-1 bytes, not UTF-8).
  const auto at = bvh.find("JOINT Arm");
  ASSERT_NE(at, std::string::npos);
  bvh.replace(at, 9, "JOINT A\xff\xferm");
  const std::string file = (wbmo::test::ScratchDir("json_output") / "latin1.bvh").string();
  std::ofstream(file) << bvh;
  const wbmo::test::CliRun r = wbmo::test::RunWbmo("mocap info --json " + wbmo::test::Quote(file));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["segment_names"][1], "A\xEF\xBF\xBD\xEF\xBF\xBDrm");
}

}  // namespace
