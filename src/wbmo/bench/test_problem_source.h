// A campaign over one of optim's test problems (g06, g07, ...: optim/test_problems.h), the
// stand-in for the lift-box roll-out in tests and for trying the campaign machinery quickly.
//
// Initial sets: "feasible" (the problem's documented feasible start) and, for constrained
// problems, "infeasible" (its documented infeasible start). Config (`wbmo benchmark --config`):
//   problem:
//     name: g06
//     evaluation_delay: 0.01   # optional, s of sleep per evaluation (a slow roll-out)
//   optimization: ...          # the campaign section (campaign.h)
#pragma once

#include <memory>
#include <string>

#include "wbmo/bench/problem_source.h"
#include "wbmo/common/yaml.h"

namespace wbmo::bench {

class TestProblemSource : public ProblemSource {
 public:
  // Throws wbmo::Error for an unknown problem name or a negative delay.
  explicit TestProblemSource(std::string problem, double evaluation_delay = 0.0);

  std::string name() const override { return problem_; }
  std::vector<std::string> SetNames() const override;
  Vec StartPoint(const std::string& set) const override;
  std::unique_ptr<optim::Problem> MakeProblem(const std::string& set) const override;
  std::string Fingerprint() const override;

 private:
  std::string problem_;
  double delay_;
  Vec feasible_, infeasible_;
};

// From the `problem` section of a config (header comment).
std::unique_ptr<TestProblemSource> ParseTestProblemSource(const YamlMap& section);

}  // namespace wbmo::bench
