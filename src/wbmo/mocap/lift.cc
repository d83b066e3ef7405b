#include "wbmo/mocap/lift.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wbmo/mocap/floor_frame.h"

namespace wbmo::mocap {
namespace {

Eigen::VectorXd MovingAverage(const Eigen::VectorXd& x, int width) {
  if (width <= 1) return x;
  const int n = static_cast<int>(x.size());
  const int lo = width / 2, hi = width - 1 - width / 2;
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int k = i - lo; k <= i + hi; ++k) s += x(std::clamp(k, 0, n - 1));  // edges repeated
    out(i) = s / width;
  }
  return out;
}

Eigen::VectorXd Derivative(const Eigen::VectorXd& x, double rate) {
  const int n = static_cast<int>(x.size());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  if (n < 2) return v;
  v(0) = (x(1) - x(0)) * rate;
  v(n - 1) = (x(n - 1) - x(n - 2)) * rate;
  for (int i = 1; i + 1 < n; ++i) v(i) = 0.5 * (x(i + 1) - x(i - 1)) * rate;
  return v;
}

double Horizontal(const Vec3& d) { return std::hypot(d.x(), d.y()); }

std::string Side(int s) { return s == 0 ? "left" : "right"; }

// Foot relocation and excursion, then the verdict of a window whose ends are set.
void Judge(const Recording& rec, const SkeletonRoles& roles, const LiftOptions& o, LiftWindow* w) {
  for (int s = 0; s < 2; ++s) {
    const Vec3 c0 = SoleCentre(rec, roles, Side(s), w->begin);
    w->foot_relocation[s] = Horizontal(SoleCentre(rec, roles, Side(s), w->end) - c0);
    double mx = 0.0;
    for (int f = w->begin; f <= w->end; ++f)
      mx = std::max(mx, Horizontal(SoleCentre(rec, roles, Side(s), f) - c0));
    w->foot_excursion[s] = mx;
  }
  w->accepted = false;
  const int worst = w->foot_relocation[0] >= w->foot_relocation[1] ? 0 : 1;
  if (w->foot_relocation[worst] > o.max_foot_motion) {
    w->reason = fmt::format(
        "a foot moved (the person stepped): the {} sole centre ends {:.3f} m from where it "
        "started (limit {:.3f} m; largest displacement {:.3f} m)",
        Side(worst), w->foot_relocation[worst], o.max_foot_motion, w->foot_excursion[worst]);
    return;
  }
  if (w->duration() < o.min_duration) {
    w->reason = fmt::format("too short: {:.2f} s < {:.2f} s", w->duration(), o.min_duration);
    return;
  }
  w->accepted = true;
  w->reason.clear();
}

std::string PostureAt(const LiftSignals& sig, const LiftOptions& o, int f, double rate) {
  return fmt::format(
      "at t={:.2f} s leg extension {:.2f} (standing needs >= {:.2f}), trunk {:.0f} "
      "deg from vertical (<= {:.0f})",
      f / rate, sig.leg_extension(f), o.standing_leg_extension, sig.trunk_deg(f),
      o.standing_trunk_deg);
}

void CheckOptions(const LiftOptions& o) {
  if (!(o.hand_low > 0) || !(o.standing_leg_extension > 0 && o.standing_leg_extension <= 1) ||
      !(o.standing_trunk_deg > 0) || !(o.hand_rest_speed > 0) || !(o.pelvis_rest_speed > 0) ||
      !(o.smoothing >= 0) || !(o.max_foot_motion > 0) || !(o.min_duration >= 0))
    throw Error("invalid lift detection options (all thresholds must be positive)");
}

}  // namespace

std::string LiftWindow::Describe() const {
  return fmt::format("{:.2f}-{:.2f} s, {} hand lowest {:.2f} m at {:.2f} s", t0, t1, picking_hand,
                     lowest_height, lowest_time);
}

LiftSignals ComputeLiftSignals(const Recording& rec, const SkeletonRoles& roles,
                               const LiftOptions& o) {
  CheckOptions(o);
  const int F = rec.frames();
  LiftSignals sig;
  std::vector<Eigen::Matrix3Xd> hip(2), knee(2), ankle(2);
  double L = 0.0;
  for (int s = 0; s < 2; ++s) {
    hip[s] = PointTrajectory(rec, roles.at(Side(s) + "_hip"));
    knee[s] = PointTrajectory(rec, roles.at(Side(s) + "_knee"));
    ankle[s] = PointTrajectory(rec, roles.at(Side(s) + "_ankle"));
    L +=
        0.5 * ((knee[s].col(0) - hip[s].col(0)).norm() + (ankle[s].col(0) - knee[s].col(0)).norm());
  }
  if (!(L > 0.0))
    Fail({rec.source.string(), 0, ""}, "leg length is zero: check the skeleton roles");
  sig.leg_length = L;
  const Eigen::Matrix3Xd neck = PointTrajectory(rec, roles.at("neck"));
  const Eigen::Matrix3Xd lh = PointTrajectory(rec, roles.at("left_hand"));
  const Eigen::Matrix3Xd rh = PointTrajectory(rec, roles.at("right_hand"));
  const Eigen::Matrix3Xd pelvis = PointTrajectory(rec, roles.at("pelvis"));
  Eigen::VectorXd hl(F), hr(F);
  sig.leg_extension.resize(F);
  sig.trunk_deg.resize(F);
  sig.standing.assign(F, false);
  for (int f = 0; f < F; ++f) {
    const double feet = LowestFootPoint(rec, roles, f);
    hl(f) = lh(2, f) - feet;
    hr(f) = rh(2, f) - feet;
    double e = 0.0;
    for (int s = 0; s < 2; ++s) {
      const double len =
          (knee[s].col(f) - hip[s].col(f)).norm() + (ankle[s].col(f) - knee[s].col(f)).norm();
      e += 0.5 * (ankle[s].col(f) - hip[s].col(f)).norm() / len;
    }
    sig.leg_extension(f) = e;
    const Vec3 trunk = neck.col(f) - 0.5 * (hip[0].col(f) + hip[1].col(f));
    sig.trunk_deg(f) =
        std::acos(std::clamp(trunk.z() / trunk.norm(), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    sig.standing[f] = e >= o.standing_leg_extension && sig.trunk_deg(f) <= o.standing_trunk_deg;
  }
  const int width = std::max(1, static_cast<int>(std::lround(o.smoothing * rec.frame_rate)));
  sig.hand_left = MovingAverage(hl, width);
  sig.hand_right = MovingAverage(hr, width);
  sig.pelvis_speed = Derivative(MovingAverage(pelvis.row(2).transpose(), width), rec.frame_rate);
  return sig;
}

std::vector<LiftWindow> DetectLifts(const Recording& rec, const SkeletonRoles& roles,
                                    const LiftOptions& o) {
  const LiftSignals sig = ComputeLiftSignals(rec, roles, o);
  const int F = rec.frames();
  const double rate = rec.frame_rate;
  const double low = o.hand_low * sig.leg_length;
  const Eigen::VectorXd h = sig.hand_left.cwiseMin(sig.hand_right);

  // 1. Excursions below the hand threshold, merged while no standing frame separates them.
  std::vector<std::pair<int, int>> runs;
  for (int f = 0; f < F;) {
    if (h(f) >= low) {
      ++f;
      continue;
    }
    int g = f;
    while (g < F && h(g) < low) ++g;
    const bool stood_between =
        !runs.empty() && std::any_of(sig.standing.begin() + runs.back().second,
                                     sig.standing.begin() + f + 1, [](bool b) { return b; });
    if (!runs.empty() && !stood_between) {
      runs.back().second = g - 1;
    } else {
      runs.emplace_back(f, g - 1);
    }
    f = g;
  }

  std::vector<LiftWindow> out;
  for (const auto& [a, b] : runs) {
    LiftWindow w;
    Eigen::Index m = 0;
    h.segment(a, b - a + 1).minCoeff(&m);
    w.lowest = a + static_cast<int>(m);
    w.lowest_time = w.lowest / rate;
    const int side = sig.hand_left(w.lowest) <= sig.hand_right(w.lowest) ? 0 : 1;
    w.picking_hand = Side(side);
    const Eigen::VectorXd& hh = side == 0 ? sig.hand_left : sig.hand_right;
    w.lowest_height = hh(w.lowest);
    const Eigen::VectorXd v = Derivative(hh, rate);
    int t0 = w.lowest;
    auto still = [&](int f) {
      return sig.standing[f] && std::abs(sig.pelvis_speed(f)) <= o.pelvis_rest_speed;
    };
    while (t0 >= 0 && !(still(t0) && v(t0) >= -o.hand_rest_speed)) --t0;
    int t1 = w.lowest;
    while (t1 < F && !(still(t1) && v(t1) <= o.hand_rest_speed)) ++t1;
    w.begin = std::max(t0, 0);
    w.end = std::min(t1, F - 1);
    w.t0 = w.begin / rate;
    w.t1 = w.end / rate;
    if (t0 < 0) {
      w.reason = "does not start standing: no standing frame before the lowest hand point at " +
                 fmt::format("t={:.2f} s ({})", w.lowest / rate, PostureAt(sig, o, 0, rate));
    } else if (t1 >= F) {
      w.reason = "does not end standing: no standing frame after the lowest hand point at " +
                 fmt::format("t={:.2f} s ({})", w.lowest / rate, PostureAt(sig, o, F - 1, rate));
    } else {
      Judge(rec, roles, o, &w);
    }
    out.push_back(w);
  }

  // 3. Partial lifts at the ends of the clip: crouched at the start or the end.
  const int nc = std::max(1, static_cast<int>(std::lround(o.crouch_duration * rate)));
  auto crouched = [&](int from, int to) {
    for (int f = std::max(from, 0); f <= std::min(to, F - 1); ++f)
      if (sig.leg_extension(f) >= o.crouch_leg_extension) return false;
    return true;
  };
  const bool covered_start = !out.empty() && out.front().begin == 0 && !out.front().accepted;
  if (F > nc && crouched(0, nc - 1) && !covered_start) {
    LiftWindow w;
    int f = 0;
    while (f < F && !sig.standing[f]) ++f;
    w.begin = 0;
    w.end = std::min(f, F - 1);
    w.t0 = 0.0;
    w.t1 = w.end / rate;
    Eigen::Index m = 0;
    h.segment(0, w.end + 1).minCoeff(&m);
    w.lowest = static_cast<int>(m);
    w.lowest_time = w.lowest / rate;
    w.picking_hand = Side(sig.hand_left(w.lowest) <= sig.hand_right(w.lowest) ? 0 : 1);
    w.lowest_height = h(w.lowest);
    w.reason = "does not start standing: the recording starts crouched (" +
               PostureAt(sig, o, 0, rate) + "); only the rising half is recorded";
    out.insert(out.begin(), w);
  }
  const bool covered_end = !out.empty() && out.back().end == F - 1 && !out.back().accepted;
  if (F > nc && crouched(F - nc, F - 1) && !covered_end) {
    LiftWindow w;
    int f = F - 1;
    while (f >= 0 && !sig.standing[f]) --f;
    w.begin = std::max(f, 0);
    w.end = F - 1;
    w.t0 = w.begin / rate;
    w.t1 = w.end / rate;
    Eigen::Index m = 0;
    h.segment(w.begin, w.end - w.begin + 1).minCoeff(&m);
    w.lowest = w.begin + static_cast<int>(m);
    w.lowest_time = w.lowest / rate;
    w.picking_hand = Side(sig.hand_left(w.lowest) <= sig.hand_right(w.lowest) ? 0 : 1);
    w.lowest_height = h(w.lowest);
    w.reason = "does not end standing: the recording ends crouched (" +
               PostureAt(sig, o, F - 1, rate) + ")";
    out.push_back(w);
  }
  return out;
}

LiftWindow CheckWindow(const Recording& rec, const SkeletonRoles& roles, double t0, double t1,
                       const LiftOptions& o, const ErrorContext& where) {
  const double rate = rec.frame_rate;
  if (!(t1 > t0)) Fail(where, "empty window {:.3f}:{:.3f} s (expected T0 < T1)", t0, t1);
  if (t0 < -0.5 / rate || t1 > rec.duration() + 0.5 / rate)
    Fail(where, "window {:.3f}:{:.3f} s is outside the recording (0-{:.3f} s)", t0, t1,
         rec.duration());
  LiftWindow w;
  w.manual = true;
  w.begin = std::clamp(static_cast<int>(std::lround(t0 * rate)), 0, rec.frames() - 1);
  w.end = std::clamp(static_cast<int>(std::lround(t1 * rate)), 0, rec.frames() - 1);
  if (w.end - w.begin < 1)
    Fail(where, "empty window {:.3f}:{:.3f} s: it holds fewer than 2 frames at {:.6g} Hz", t0, t1,
         rate);
  w.t0 = w.begin / rate;
  w.t1 = w.end / rate;
  const LiftSignals sig = ComputeLiftSignals(rec, roles, o);
  const Eigen::VectorXd h = sig.hand_left.cwiseMin(sig.hand_right);
  Eigen::Index m = 0;
  h.segment(w.begin, w.end - w.begin + 1).minCoeff(&m);
  w.lowest = w.begin + static_cast<int>(m);
  w.lowest_time = w.lowest / rate;
  w.picking_hand = Side(sig.hand_left(w.lowest) <= sig.hand_right(w.lowest) ? 0 : 1);
  w.lowest_height = h(w.lowest);
  if (!sig.standing[w.begin]) {
    w.reason = "does not start standing (" + PostureAt(sig, o, w.begin, rate) + ")";
  } else if (!sig.standing[w.end]) {
    w.reason = "does not end standing (" + PostureAt(sig, o, w.end, rate) + ")";
  } else {
    Judge(rec, roles, o, &w);
  }
  return w;
}

WindowSpec ParseWindowSpec(const std::string& text, const ErrorContext& where) {
  WindowSpec s;
  s.text = text;
  auto number = [&](const std::string& t) {
    char* end = nullptr;
    const double x = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(x))
      Fail(where, "window '{}': '{}' is not a number of seconds (expected auto, auto@T or T0:T1)",
           text, t);
    return x;
  };
  if (text == "auto") return s;
  if (text.rfind("auto@", 0) == 0) {
    s.kind = WindowSpec::Kind::kAutoAt;
    s.at = number(text.substr(5));
    return s;
  }
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    Fail(where, "window '{}': expected auto, auto@T or T0:T1 (seconds)", text);
  s.kind = WindowSpec::Kind::kManual;
  s.t0 = number(text.substr(0, colon));
  s.t1 = number(text.substr(colon + 1));
  if (!(s.t1 > s.t0)) Fail(where, "empty window '{}' (expected T0 < T1)", text);
  return s;
}

std::vector<LiftWindow> SelectLifts(const Recording& rec, const SkeletonRoles& roles,
                                    const WindowSpec& spec, const LiftOptions& o,
                                    const ErrorContext& where) {
  const std::string file = rec.source.filename().string();
  if (spec.kind == WindowSpec::Kind::kManual) {
    LiftWindow w = CheckWindow(rec, roles, spec.t0, spec.t1, o, where);
    if (!w.accepted) Fail(where, "{}: window {} rejected: {}", file, spec.text, w.reason);
    return {w};
  }
  const std::vector<LiftWindow> all = DetectLifts(rec, roles, o);
  if (all.empty()) {
    const LiftSignals sig = ComputeLiftSignals(rec, roles, o);
    Fail(where,
         "{}: no lift found: the hands never go below {:.2f} m above the feet ({} x leg length "
         "{:.3f} m; lowest {:.2f} m)",
         file, o.hand_low * sig.leg_length, o.hand_low, sig.leg_length,
         sig.hand_left.cwiseMin(sig.hand_right).minCoeff());
  }
  std::vector<LiftWindow> chosen;
  std::string reasons;
  for (const auto& w : all) {
    const bool match =
        spec.kind == WindowSpec::Kind::kAuto || (spec.at >= w.t0 - 1e-9 && spec.at <= w.t1 + 1e-9);
    if (!match) continue;
    if (w.accepted) {
      chosen.push_back(w);
    } else {
      reasons += fmt::format("\n  {}: {}", w.Describe(), w.reason);
    }
  }
  if (!chosen.empty()) return chosen;
  if (spec.kind == WindowSpec::Kind::kAutoAt && reasons.empty()) {
    std::string list;
    for (const auto& w : all) list += fmt::format("\n  {}", w.Describe());
    Fail(where, "{}: no detected lift contains t={:.2f} s; detected:{}", file, spec.at, list);
  }
  Fail(where, "{}: every detected lift is rejected:{}", file, reasons);
}

Eigen::Matrix3Xd ResampleOnPhase(const Eigen::Matrix3Xd& x, double rate, double t0, double t1,
                                 int samples) {
  if (samples < 2)
    throw Error(fmt::format("phase resampling needs at least 2 samples, got {}", samples));
  const int F = static_cast<int>(x.cols());
  // A NaN time would become an out-of-range frame index (issue #12: a segfault).
  if (F == 0 || !std::isfinite(t0) || !std::isfinite(t1) || !(rate > 0.0) || !std::isfinite(rate))
    throw Error(
        fmt::format("phase resampling needs frames and finite times and rate, got {} "
                    "frames, {}-{} s at {} Hz",
                    F, t0, t1, rate));
  Eigen::Matrix3Xd out(3, samples);
  for (int k = 0; k < samples; ++k) {
    const double z = static_cast<double>(k) / (samples - 1);
    const double fr = std::clamp((t0 + z * (t1 - t0)) * rate, 0.0, static_cast<double>(F - 1));
    const int i = std::min(static_cast<int>(std::floor(fr)), F - 2 < 0 ? 0 : F - 2);
    const double a = F > 1 ? fr - i : 0.0;
    out.col(k) = F > 1 ? ((1.0 - a) * x.col(i) + a * x.col(i + 1)).eval() : x.col(0).eval();
  }
  return out;
}

}  // namespace wbmo::mocap
