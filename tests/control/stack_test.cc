#include "wbmo/control/stack.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "control/control_test_util.h"

namespace wbmo::control {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kNames = {"LeftFoot", "RightFoot", "Head", "Waist",
                                         "LeftHand", "RightHand", "CoM",  "Posture"};

std::string ErrorOf(const std::string& expr) {
  return testing::ErrorOf([&] { ParseStack(expr, kNames); });
}

TEST(Stack, ParsesThePapersS1) {
  const Stack s =
      ParseStack("(LeftFoot + RightFoot + Head + Waist) / (LeftHand + RightHand + CoM)", kNames);
  ASSERT_EQ(s.num_levels(), 2);
  ASSERT_EQ(s.levels[0].terms.size(), 4u);
  ASSERT_EQ(s.levels[1].terms.size(), 3u);
  EXPECT_EQ(s.levels[0].terms[0].task, 0);
  EXPECT_EQ(s.levels[0].terms[3].task, 3);
  EXPECT_EQ(s.levels[1].terms[2].task, 6);
  for (const auto& l : s.levels)
    for (const auto& t : l.terms) EXPECT_EQ(t.weight, 1.0);
}

TEST(Stack, WeightsPrecedenceAndRoundTrip) {
  const Stack s = ParseStack("LeftFoot + 0.5*CoM / 2 * (Head + 3*Waist) / Posture", kNames);
  ASSERT_EQ(s.num_levels(), 3);
  EXPECT_EQ(s.levels[0].terms[1].task, 6);
  EXPECT_DOUBLE_EQ(s.levels[0].terms[1].weight, 0.5);
  EXPECT_DOUBLE_EQ(s.levels[1].terms[0].weight, 2.0);
  EXPECT_DOUBLE_EQ(s.levels[1].terms[1].weight, 6.0);
  EXPECT_EQ(s.levels[2].terms[0].task, 7);
  const std::string text = ToString(s, kNames);
  EXPECT_EQ(text, "(LeftFoot + 0.5*CoM) / (2*Head + 6*Waist) / (Posture)");
  const Stack again = ParseStack(text, kNames);
  ASSERT_EQ(again.num_levels(), 3);
  EXPECT_EQ(ToString(again, kNames), text);
  // A parenthesized hierarchy standing alone is spliced into levels.
  EXPECT_EQ(ParseStack("(LeftFoot / Head) / CoM", kNames).num_levels(), 3);
  EXPECT_EQ(ParseStack("  CoM  ", kNames).num_levels(), 1);
  EXPECT_DOUBLE_EQ(ParseStack("1e-1 * CoM", kNames).levels[0].terms[0].weight, 0.1);
}

TEST(Stack, ErrorsNameThePosition) {
  EXPECT_THAT(ErrorOf("(LeftFoot + Feet) / CoM"), HasSubstr("position 13: unknown task 'Feet'"));
  EXPECT_THAT(ErrorOf("(LeftFoot + RightFoot / CoM"), HasSubstr("position 1: unclosed '('"));
  EXPECT_THAT(ErrorOf("LeftFoot + / CoM"), HasSubstr("position 12: expected a task name, got '/'"));
  EXPECT_THAT(ErrorOf("LeftFoot CoM"), HasSubstr("position 10: expected '+', '/' or the end"));
  EXPECT_THAT(ErrorOf("LeftFoot)"), HasSubstr("position 9: unbalanced ')'"));
  EXPECT_THAT(ErrorOf("-0.5*CoM"), HasSubstr("position 1: negative weights are not allowed"));
  EXPECT_THAT(ErrorOf("0*CoM"), HasSubstr("position 1: weight must be > 0"));
  EXPECT_THAT(ErrorOf("0.5 CoM"), HasSubstr("expected '*' after the weight"));
  EXPECT_THAT(ErrorOf("CoM + (Head / Waist)"), HasSubstr("position 7: a hierarchy"));
  EXPECT_THAT(ErrorOf("2*(Head / Waist)"), HasSubstr("a weight cannot multiply a hierarchy"));
  EXPECT_THAT(ErrorOf("CoM / CoM"), HasSubstr("position 7: task 'CoM' appears more than once"));
  EXPECT_THAT(ErrorOf(""), HasSubstr("empty stack"));
  EXPECT_THAT(ErrorOf("   "), HasSubstr("empty stack"));
  EXPECT_THAT(ErrorOf("()"), HasSubstr("empty parentheses"));
  EXPECT_THAT(ErrorOf("CoM /"), HasSubstr("position 6: expected a task name, got the end"));
  EXPECT_THAT(ErrorOf("Head"), HasSubstr("no error"));
}

}  // namespace
}  // namespace wbmo::control
