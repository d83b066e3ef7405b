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
  std::string mvnx =
      wbmo::test::ReadFile(std::string(WBMO_SOURCE_DIR) + "/tests/data/mocap/tiny.mvnx");
  // Every "Child" (segment label and joint connector) becomes "Ch\xff\xfeild" (Latin-1 bytes).
  for (auto at = mvnx.find("Child"); at != std::string::npos; at = mvnx.find("Child", at))
    mvnx.replace(at, 5, "Ch\xff\xfeild");
  const std::string file = (wbmo::test::ScratchDir("json_output") / "latin1.mvnx").string();
  std::ofstream(file) << mvnx;
  const wbmo::test::CliRun r = wbmo::test::RunWbmo("mocap info --json " + wbmo::test::Quote(file));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["segment_names"][1], "Ch\xEF\xBF\xBD\xEF\xBF\xBDild");
}

}  // namespace
