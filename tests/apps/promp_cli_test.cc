// `wbmo promp sample` bounds what it allocates (issue #12: a count without a bound surfaced as
// "wbmo: error: std::bad_alloc", naming nothing).
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace {

using ::testing::HasSubstr;

TEST(PrompCli, SampleRefusesMoreRowsThanItCanHoldNamingTheOptions) {
  const std::string out = (wbmo::test::ScratchDir("promp_cli") / "s.csv").string();
  const std::string promp = wbmo::test::Src("tests/data/bad_inputs/base/promp.json");
  const wbmo::test::CliRun big = wbmo::test::RunWbmo(
      "promp sample " + promp + " --n 1000000 --points 100000 --out " + wbmo::test::Quote(out));
  EXPECT_EQ(big.exit_code, 1);
  EXPECT_THAT(big.err, HasSubstr("--n: --n 1000000 x --points 100000 = 100000000000 rows: at "
                                 "most 10000000"));
  const wbmo::test::CliRun ok = wbmo::test::RunWbmo(
      "promp sample " + promp + " --n 3 --points 11 --out " + wbmo::test::Quote(out));
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

}  // namespace
