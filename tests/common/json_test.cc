#include "wbmo/common/json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.h"

#include "wbmo/common/error.h"

namespace wbmo {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string ErrorOf(const std::string& text) {
  return wbmo::ErrorOf([&] { ParseJson(text, "in.json"); });
}

TEST(Json, ParsesValidText) {
  EXPECT_EQ(ParseJson("{\"a\": [1, 2], \"b\": {\"a\": 3}}", "x.json")["b"]["a"], 3);
}

TEST(Json, SyntaxErrorsNameTheLineWithoutTheLibraryPrefix) {
  const std::string err = ErrorOf("{\"a\": 1,\n \"b\": 2,\n \"c\" 3}");
  EXPECT_THAT(err, HasSubstr("in.json:3: invalid JSON: "));
  EXPECT_THAT(err, Not(HasSubstr("json.exception")));
  EXPECT_THAT(ErrorOf(""), HasSubstr("in.json:1: invalid JSON: "));
  EXPECT_THAT(ErrorOf("{\"a\":\n[1e309]}"),
              HasSubstr("in.json:2: invalid JSON: number overflow parsing '1e309'"));
}

TEST(Json, RejectsADuplicateKeyInOneObject) {
  EXPECT_THAT(ErrorOf("{\"w\": 1, \"v\": {\"w\": 2, \"w\": 3}}"),
              HasSubstr("in.json: w: duplicate key"));
  EXPECT_EQ(ErrorOf("{\"w\": 1, \"v\": {\"w\": 2}, \"u\": [{\"w\": 1}, {\"w\": 2}]}"), "no error");
}

}  // namespace
}  // namespace wbmo
