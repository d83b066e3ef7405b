#include "wbmo/common/table.h"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.h"

#include "wbmo/common/error.h"

namespace wbmo {
namespace {

using ::testing::HasSubstr;

std::filesystem::path TempFile(const std::string& name, const std::string& text) {
  auto p = std::filesystem::temp_directory_path() / ("wbmo_table_" + name);
  std::ofstream(p) << text;
  return p;
}

std::string ErrorOf(const std::filesystem::path& p) {
  return wbmo::ErrorOf([&] { ReadCsv(p); });
}

TEST(Table, RoundTripIsExact) {
  Table t;
  t.columns = {"phase", "x"};
  t.data.resize(3, 2);
  t.data << 0, 1.0 / 3.0, 0.5, -2e-17, 1, 123456.789012345678;
  t.SetMeta("duration", "2.5");
  const auto p = std::filesystem::temp_directory_path() / "wbmo_table_rt.csv";
  WriteCsv(p, t);
  const Table r = ReadCsv(p);
  EXPECT_EQ(r.columns, t.columns);
  EXPECT_EQ(r.data, t.data);
  EXPECT_DOUBLE_EQ(r.MetaNumber("duration"), 2.5);
  EXPECT_EQ(r.Column("x")[0], 1.0 / 3.0);
}

TEST(Table, BrokenFilesNameFileAndLine) {
  EXPECT_THAT(ErrorOf(TempFile("short.csv", "a,b\n1,2\n3\n")),
              HasSubstr("wbmo_table_short.csv:3: expected 2 values, got 1"));
  EXPECT_THAT(ErrorOf(TempFile("nan.csv", "a,b\n1,nan\n")), HasSubstr(":2: b: value is not finite"));
  EXPECT_THAT(ErrorOf(TempFile("text.csv", "a,b\n1,x\n")), HasSubstr(":2: b: expected a number"));
  EXPECT_THAT(ErrorOf(TempFile("empty.csv", "# only: meta\n")), HasSubstr("no header line"));
  EXPECT_THAT(ErrorOf("/nonexistent.csv"), HasSubstr("cannot open file"));
  // Issue #12: a duplicated column used to load, and Column() silently returned the first.
  EXPECT_THAT(ErrorOf(TempFile("dup.csv", "# d: 1\nphase,x,phase\n0,1,2\n")),
              HasSubstr("wbmo_table_dup.csv:2: phase: column 3 repeats column 1"));
}

TEST(Table, MissingColumnAndMetaAreErrors) {
  const Table t = ReadCsv(TempFile("ok.csv", "# duration: abc\na\n1\n"));
  EXPECT_THROW(t.Column("b"), Error);
  EXPECT_THROW(t.MetaNumber("duration"), Error);
  EXPECT_THROW(t.Meta("source"), Error);
}

}  // namespace
}  // namespace wbmo
