#include "wbmo/control/controller.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/control/factory.h"

namespace wbmo::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

Controller::Controller(const robot::RobotModel& model, const ControllerConfig& config)
    : model_(model), data_(model), stack_(config.stack), period_(config.control_period) {
  const int nv = model.nv();
  if (!(period_ > 0.0)) throw Error(config.where, "control period must be > 0");
  const std::size_t L = config.stack.levels.size();
  if (config.regularization.size() == 1) {
    eps_.assign(L, config.regularization[0]);
  } else if (config.regularization.size() == L) {
    eps_ = config.regularization;
  } else if (L > 0) {
    throw Error(config.where, fmt::format("{} regularization values for {} levels",
                                          config.regularization.size(), L));
  }
  for (double e : eps_)
    if (!(e >= 0.0)) throw Error(config.where, "regularization must be >= 0");
  // Tasks, resolved on the model (control/factory.h).
  for (const TaskConfig& tc : config.tasks) {
    tasks_.push_back(MakeTask(model, tc));
    config_weight_.push_back(tc.weight);
    if (tc.gain * period_ > 1.0 + 1e-12)
      throw Error(tc.where, fmt::format("gain {} 1/s times the control period {} s is {} > 1: the "
                                        "discrete loop would overshoot (use gain <= 1/T)",
                                        tc.gain, period_, tc.gain * period_));
  }
  for (const auto& level : stack_.levels)
    for (const auto& term : level.terms)
      if (term.task < 0 || term.task >= num_tasks() || !(term.weight > 0.0))
        throw Error(config.where, "stack refers to a task that does not exist or has weight <= 0");
  // Limits, each with its block of inequality rows.
  limits_ = MakeLimits(model, config);
  int m_in = 0;
  for (const auto& limit : limits_) {
    limit_row0_.push_back(m_in);
    m_in += limit->num_rows();
  }

  // Row layout: level by level, term by term.
  int row = 0;
  for (const auto& level : stack_.levels) {
    level_row0_.push_back(row);
    for (const auto& term : level.terms) {
      const double w = term.weight * config_weight_[static_cast<std::size_t>(term.task)];
      terms_.push_back(Term{term.task, row, std::sqrt(w)});
      row += tasks_[static_cast<std::size_t>(term.task)]->dim();
    }
    level_rows_.push_back(row - level_row0_.back());
  }
  J_all_.setZero(row, nv);
  e_all_.setZero(row);
  b_all_.setZero(row);
  tmp_rows_.setZero(row);
  lb_.setZero(nv);
  ub_.setZero(nv);
  G_.setZero(m_in, nv);
  h_.setZero(m_in);
  dq_prev_.setZero(nv);
  qp::QpOptions qo;
  qo.max_iterations = config.qp_max_iterations;
  qo.equality_multipliers = false;  // only dq is used
  for (int k = 0; k < stack_.num_levels(); ++k) {
    problems_.emplace_back();
    problems_.back().Resize(nv, level_row0_[static_cast<std::size_t>(k)], m_in, true,
                            level_rows_[static_cast<std::size_t>(k)]);
    problems_.back().lambda = eps_[static_cast<std::size_t>(k)];
    solvers_.emplace_back(qo);
  }
  result_.dq.setZero(nv);
  result_.levels.resize(static_cast<std::size_t>(stack_.num_levels()));
  result_.reason.reserve(256);

  // References at home, and one step there to size every workspace.
  HoldCurrent(model.home_qpos());
  Step(model.home_qpos());
}

Controller::~Controller() = default;

int Controller::FindTask(const std::string& name) const {
  for (int i = 0; i < num_tasks(); ++i)
    if (tasks_[static_cast<std::size_t>(i)]->name() == name) return i;
  return -1;
}

int Controller::TaskIndex(const std::string& name) const {
  const int i = FindTask(name);
  if (i < 0) {
    std::string known;
    for (const auto& t : tasks_) known += (known.empty() ? "" : ", ") + t->name();
    throw Error(fmt::format("controller: unknown task '{}' (tasks: {})", name, known));
  }
  return i;
}

ReferenceHandle Controller::Reference(const std::string& task, const std::string& row) const {
  const int t = TaskIndex(task);
  const Task& tk = *tasks_[static_cast<std::size_t>(t)];
  const int r = tk.FindRow(row);
  if (r < 0 || !tk.RowSettable(r)) {
    std::string rows;
    for (int i = 0; i < tk.dim(); ++i)
      if (tk.RowSettable(i)) rows += (rows.empty() ? "" : ", ") + tk.RowName(i);
    throw Error(fmt::format("controller: task '{}' has no scalar reference '{}' (it has: {})", task,
                            row, rows.empty() ? "none" : rows));
  }
  return ReferenceHandle{t, r};
}

void Controller::set_control_period(double seconds) {
  if (!(seconds > 0.0))
    throw Error(fmt::format("controller: control period {} s, expected > 0", seconds));
  for (const auto& t : tasks_)
    if (t->gain() * seconds > 1.0 + 1e-12)
      throw Error(
          fmt::format("controller: task {}: gain {} 1/s times the control period {} s is "
                      "> 1 (use gain <= 1/T)",
                      t->name(), t->gain(), seconds));
  period_ = seconds;
}

void Controller::HoldCurrent(const Vec& qpos) {
  robot::ForwardKinematics(model_, &data_, qpos);
  for (auto& t : tasks_) t->HoldCurrent(model_, data_);
}

const qp::QpProblem& Controller::level_problem(int k) const {
  return problems_[static_cast<std::size_t>(k)];
}

void Controller::ComputeTasks(const Vec& qpos) {
  robot::ForwardKinematics(model_, &data_, qpos);
  for (const Term& term : terms_) {
    Task& t = *tasks_[static_cast<std::size_t>(term.task)];
    const int d = t.dim();
    auto e = e_all_.segment(term.row0, d);
    auto J = J_all_.middleRows(term.row0, d);
    t.Compute(model_, &data_, e, J);
    auto b = b_all_.segment(term.row0, d);
    t.DesiredVelocity(e, b);
    if (term.sqrt_weight != 1.0) {
      J *= term.sqrt_weight;
      b *= term.sqrt_weight;
    }
  }
  // Limits: the bounds tightened limit by limit from +-inf, each limit's own rows.
  lb_.setConstant(-kInf);
  ub_.setConstant(kInf);
  for (std::size_t i = 0; i < limits_.size(); ++i) {
    Limit& limit = *limits_[i];
    limit.ComputeBounds(model_, data_, qpos, period_, lb_, ub_);
    if (const int n = limit.num_rows(); n > 0)
      limit.ComputeRows(model_, &data_, period_, G_.middleRows(limit_row0_[i], n),
                        h_.segment(limit_row0_[i], n));
  }
}

void Controller::SolveHierarchy() {
  StepResult& res = result_;
  res.ok = true;
  res.failed_level = -1;
  res.reason.clear();
  dq_prev_.setZero();
  const int L = stack_.num_levels();
  for (int k = 0; k < L; ++k) {
    qp::QpProblem& p = problems_[static_cast<std::size_t>(k)];
    const int r0 = level_row0_[static_cast<std::size_t>(k)];
    const int rows = level_rows_[static_cast<std::size_t>(k)];
    const auto A = J_all_.middleRows(r0, rows);
    const auto b = b_all_.segment(r0, rows);
    // Eq. 1 as a QP in least-squares form: H = A'A + eps I, g = -A'b.
    p.M = A;
    p.g.noalias() = A.transpose() * b;  // -(A'b) would evaluate the product into a temporary
    p.g = -p.g;
    // Hard priority: the achieved values of every higher level.
    if (r0 > 0) {
      p.A_eq = J_all_.topRows(r0);
      p.b_eq.noalias() = p.A_eq * dq_prev_;
    }
    p.lb = lb_;
    p.ub = ub_;
    if (G_.rows() > 0) {
      p.C = G_;
      p.u = h_;
    }
    const qp::QpResult& qr = solvers_[static_cast<std::size_t>(k)].SolveWarm(p);
    LevelReport& rep = res.levels[static_cast<std::size_t>(k)];
    rep.status = qr.status;
    rep.rows = rows;
    rep.iterations = qr.iterations;
    rep.active = qr.active.Count();
    if (!qr.ok()) {
      res.ok = false;
      res.failed_level = k;
      res.reason = fmt::format("level {}: {}: {}", k, qp::ToString(qr.status), qr.reason);
      for (int j = k + 1; j < L; ++j) {
        res.levels[static_cast<std::size_t>(j)] = LevelReport{};
        res.levels[static_cast<std::size_t>(j)].status = qr.status;
      }
      break;
    }
    dq_prev_ = qr.x;
    auto t = tmp_rows_.head(rows);
    t.noalias() = A * dq_prev_;
    t -= b;
    rep.residual = t.norm();
  }
  res.dq = dq_prev_;
}

const StepResult& Controller::Step(const Vec& qpos) {
  ComputeTasks(qpos);
  SolveHierarchy();
  return result_;
}

}  // namespace wbmo::control
