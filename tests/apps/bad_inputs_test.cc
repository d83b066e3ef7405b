// Issue #12: every file of the bad-input corpus (tests/data/bad_inputs/<format>/, written by
// make_corpus.py from the shipped files) goes through the `wbmo` command that reads that
// format and must give exit status 1 and ONE line on stderr naming the file and the line or
// key: no signal, no exit 0, no timeout (each run is bounded to 60 s). The unmutated bases in
// tests/data/bad_inputs/base/ must pass, so that each mutation is what gets rejected.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace {

namespace fs = std::filesystem;
using wbmo::test::CliRun;
using wbmo::test::Quote;
using wbmo::test::Src;

const fs::path kCorpus = fs::path(WBMO_SOURCE_DIR) / "tests" / "data" / "bad_inputs";

// The arguments that make `wbmo` read `file` of `format`.
std::string CommandFor(const std::string& format, const fs::path& file) {
  const std::string f = Quote(file.string());
  const std::string scratch = wbmo::test::ScratchDir("bad_inputs").string();
  if (format == "bvh" || format == "mvnx") return "mocap info " + f;
  if (format == "config") return "rollout --set r1 --config " + f;
  if (format == "robot") return "model info " + f;
  if (format == "manifest")
    return "retarget --manifest " + f + " --robot " + Src("models/icub") + " --out-dir " +
           Quote(scratch);
  if (format == "promp") return "promp sample " + f + " --out " + Quote(scratch + "/s.csv");
  if (format == "weights")
    return "rollout --set r1 --config " + Src("configs/lift_box.yaml") + " --weights " + f;
  ADD_FAILURE() << "no command for format " << format;
  return "";
}

CliRun RunBounded(const std::string& format, const fs::path& file) {
  return wbmo::test::RunWbmo(CommandFor(format, file), "timeout -s KILL 60");
}

struct Case {
  std::string format;
  fs::path file;
};

std::vector<Case> Corpus() {
  std::vector<Case> out;
  for (const char* format : {"bvh", "mvnx", "config", "robot", "manifest", "promp", "weights"}) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(kCorpus / format)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) out.push_back({format, f});
  }
  return out;
}

// Whether `err` is "wbmo: error: <file>:<line>: ..." or "wbmo: error: <file>[:<line>]: <key>: ..."
// (hand-written: GCC 12's std::regex trips -Werror=maybe-uninitialized in the ASan build).
bool NamesFileAndLineOrKey(const std::string& err, const std::string& file) {
  const std::string head = "wbmo: error: " + file;
  if (err.rfind(head, 0) != 0) return false;
  std::size_t at = head.size();
  bool line = false;
  if (at < err.size() && err[at] == ':' && at + 1 < err.size() &&
      std::isdigit(static_cast<unsigned char>(err[at + 1]))) {
    ++at;
    while (at < err.size() && std::isdigit(static_cast<unsigned char>(err[at]))) ++at;
    line = true;
  }
  if (err.compare(at, 2, ": ") != 0) return false;
  if (line) return true;
  // No line: a key must follow, "<key>: ".
  const std::size_t key_end = err.find(": ", at + 2);
  return key_end != std::string::npos && key_end > at + 2 && err.find(' ', at + 2) >= key_end;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitsOneWithOneLineNamingTheFileAndLineOrKey) {
  const Case& c = GetParam();
  const CliRun r = RunBounded(c.format, c.file);
  EXPECT_EQ(r.exit_code, 1) << "(137 = killed at the 60 s bound, 139 = segfault)\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << r.err;
  // "wbmo: error: <file>:<line>: ..." or "wbmo: error: <file>[:<line>]: <key>: ...".
  EXPECT_TRUE(NamesFileAndLineOrKey(r.err, c.file.string())) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(Corpus()),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           std::string name = param_info.param.format + "_" +
                                              param_info.param.file.stem().string();
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

TEST(BadInputs, TheMessageCheckAcceptsFileLineOrKeyOnly) {
  EXPECT_TRUE(NamesFileAndLineOrKey("wbmo: error: a.yaml:3: x: bad\n", "a.yaml"));
  EXPECT_TRUE(NamesFileAndLineOrKey("wbmo: error: a.yaml:12: bad value\n", "a.yaml"));
  EXPECT_TRUE(NamesFileAndLineOrKey("wbmo: error: a.json: sigma_w[0][0]: too big\n", "a.json"));
  EXPECT_FALSE(NamesFileAndLineOrKey("wbmo: error: a.json: something went wrong\n", "a.json"));
  EXPECT_FALSE(NamesFileAndLineOrKey("wbmo: error: b.yaml:3: x: bad\n", "a.yaml"));
  EXPECT_FALSE(NamesFileAndLineOrKey("error: a.yaml:3: bad\n", "a.yaml"));
}

TEST(BadInputs, CorpusHasAtLeast80FilesInEveryFormat) {
  const std::vector<Case> all = Corpus();
  EXPECT_GE(all.size(), 80u);
  for (const char* format : {"bvh", "mvnx", "config", "robot", "manifest", "promp", "weights"})
    EXPECT_GE(
        std::count_if(all.begin(), all.end(), [&](const Case& c) { return c.format == format; }), 5)
        << format;
}

TEST(BadInputs, TheUnmutatedBasesAreAccepted) {
  for (const auto& [format, name] :
       std::vector<std::pair<std::string, std::string>>{{"bvh", "base.bvh"},
                                                        {"mvnx", "base.mvnx"},
                                                        {"config", "lift_box.yaml"},
                                                        {"robot", "robot.yaml"},
                                                        {"manifest", "manifest.yaml"},
                                                        {"promp", "promp.json"},
                                                        {"weights", "weights.json"}}) {
    const CliRun r = RunBounded(format, kCorpus / "base" / name);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
  }
}

}  // namespace
