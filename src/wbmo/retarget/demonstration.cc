#include "wbmo/retarget/demonstration.h"

#include <cmath>

#include "wbmo/common/error.h"
#include "wbmo/mocap/numbers.h"
#include "wbmo/retarget/body_points.h"

namespace wbmo::retarget {
namespace {

std::string Num(double x) { return mocap::FormatNumber(x); }

}  // namespace

const std::vector<std::string>& Quantities() {
  static const std::vector<std::string> q = [] {
    std::vector<std::string> names;
    for (const BodyPoint& p : BodyPoints())
      if (p.retargeted) names.emplace_back(p.name);
    return names;
  }();
  return q;
}

std::vector<std::string> DemonstrationColumns() {
  std::vector<std::string> c = {"phase"};
  for (const std::string prefix : {"", "human_"})
    for (const auto& q : Quantities())
      for (const char* axis : {"_x", "_y", "_z"}) c.push_back(prefix + q + axis);
  return c;
}

namespace {

// Splits a column name into (robot?, point, axis): "human_lhand_z" -> (false, "lhand", 2).
bool ParseColumn(const std::string& name, bool* robot, std::string* point, int* axis) {
  if (name.size() < 3 || name[name.size() - 2] != '_') return false;
  const char a = name.back();
  if (a < 'x' || a > 'z') return false;
  *axis = a - 'x';
  const std::string base = name.substr(0, name.size() - 2);
  *robot = base.rfind("human_", 0) != 0;
  *point = *robot ? base : base.substr(6);
  return true;
}

}  // namespace

bool Demonstration::HasColumn(const std::string& name) const {
  if (name == "phase") return phase.size() > 0;
  bool robot = true;
  std::string point;
  int axis = 0;
  if (!ParseColumn(name, &robot, &point, &axis)) return false;
  return (robot ? robot_position : human_position).count(point) > 0;
}

Vec Demonstration::Column(const std::string& name) const {
  if (!HasColumn(name)) Fail({id, 0, name}, "demonstration has no column '{}'", name);
  if (name == "phase") return phase;
  bool robot = true;
  std::string point;
  int axis = 0;
  ParseColumn(name, &robot, &point, &axis);
  return (robot ? robot_position : human_position).at(point).row(axis).transpose();
}

const Eigen::Matrix3Xd& Demonstration::Trajectory(const std::string& quantity) const {
  const bool human = quantity.rfind("human_", 0) == 0;
  const auto& positions = human ? human_position : robot_position;
  const auto it = positions.find(human ? quantity.substr(6) : quantity);
  if (it == positions.end()) Fail({id, 0, quantity}, "demonstration has no trajectory '{}'", quantity);
  return it->second;
}

bool Demonstration::AllFinite() const {
  bool finite = phase.allFinite();
  for (const auto* positions : {&robot_position, &human_position})
    for (const auto& [point, p] : *positions) finite = finite && p.allFinite();
  return finite;
}

Table ToTable(const Demonstration& d) {
  Table t;
  t.columns = DemonstrationColumns();
  t.data.resize(d.samples(), static_cast<Eigen::Index>(t.columns.size()));
  for (Eigen::Index c = 0; c < t.data.cols(); ++c)
    t.data.col(c) = d.Column(t.columns[static_cast<std::size_t>(c)]);
  t.SetMeta("id", d.id);
  t.SetMeta("source", d.source);
  t.SetMeta("duration", Num(d.duration));
  t.SetMeta("window", Num(d.t0) + ":" + Num(d.t1));
  t.SetMeta("picking_hand", d.picking_hand);
  if (d.frame_rate > 0.0) t.SetMeta("frame_rate", Num(d.frame_rate));
  if (d.file_frame_rate > 0.0) t.SetMeta("file_frame_rate", Num(d.file_frame_rate));
  if (!d.group.empty()) t.SetMeta("group", d.group);
  t.SetMeta("robot", d.robot);
  t.SetMeta("com_source", d.com_source);
  t.SetMeta("samples", std::to_string(d.samples()));
  for (const auto& [k, v] : d.ratio) t.SetMeta("ratio." + k, Num(v));
  for (const auto& [k, v] : d.chains) t.SetMeta("chains." + k, v);
  for (const auto& [k, v] : d.human_length) t.SetMeta("human_length." + k, Num(v));
  for (const auto& [k, v] : d.robot_length) t.SetMeta("robot_length." + k, Num(v));
  return t;
}

Demonstration FromTable(const Table& t) {
  Demonstration d;
  d.id = t.Meta("id");
  d.source = t.HasMeta("source") ? t.Meta("source") : "";
  d.duration = t.MetaNumber("duration");
  if (!(d.duration > 0)) Fail({t.source, 0, "duration"}, "duration must be positive");
  const std::string& w = t.Meta("window");
  const auto colon = w.find(':');
  char* e1 = nullptr;
  char* e2 = nullptr;
  if (colon == std::string::npos) Fail({t.source, 0, "window"}, "expected T0:T1, got '{}'", w);
  const std::string a = w.substr(0, colon), b = w.substr(colon + 1);
  d.t0 = std::strtod(a.c_str(), &e1);
  d.t1 = std::strtod(b.c_str(), &e2);
  if (*e1 != '\0' || *e2 != '\0' || !(d.t1 > d.t0))
    Fail({t.source, 0, "window"}, "expected T0:T1 with T0 < T1, got '{}'", w);
  d.picking_hand = t.Meta("picking_hand");
  if (d.picking_hand != "left" && d.picking_hand != "right")
    Fail({t.source, 0, "picking_hand"}, "expected left or right, got '{}'", d.picking_hand);
  d.group = t.HasMeta("group") ? t.Meta("group") : "";
  for (auto [key, out] :
       {std::pair{"frame_rate", &d.frame_rate}, std::pair{"file_frame_rate", &d.file_frame_rate}}) {
    if (!t.HasMeta(key)) continue;
    *out = t.MetaNumber(key);
    if (!std::isfinite(*out) || !(*out > 0.0))
      Fail({t.source, 0, key}, "expected a positive frame rate in Hz, got '{}'", t.Meta(key));
  }
  d.robot = t.HasMeta("robot") ? t.Meta("robot") : "";
  d.com_source = t.HasMeta("com_source") ? t.Meta("com_source") : "";
  for (const auto& entry : t.meta) {
    const std::string& key = entry.first;
    const std::string& value = entry.second;
    auto take = [&](const std::string& prefix, std::map<std::string, double>* out) {
      if (key.rfind(prefix, 0) == 0) (*out)[key.substr(prefix.size())] = t.MetaNumber(key);
    };
    take("ratio.", &d.ratio);
    take("human_length.", &d.human_length);
    take("robot_length.", &d.robot_length);
    if (key.rfind("chains.", 0) == 0) d.chains[key.substr(7)] = value;
  }
  if (t.columns.empty() || t.columns[0] != "phase")
    Fail({t.source, 0, ""}, "the first column must be 'phase'");
  for (const std::string& c : DemonstrationColumns())
    if (!t.HasColumn(c)) Fail({t.source, 0, c}, "missing column '{}'", c);
  d.phase = t.Column("phase");
  for (const std::string& q : Quantities()) {
    for (const bool robot : {true, false}) {
      Eigen::Matrix3Xd p(3, t.data.rows());
      for (int axis = 0; axis < 3; ++axis)
        p.row(axis) = t.Column((robot ? "" : "human_") + q + "_" + "xyz"[axis]).transpose();
      (robot ? d.robot_position : d.human_position)[q] = p;
    }
  }
  const Vec& z = d.phase;
  if (z.size() < 2 || z(0) != 0.0 || z(z.size() - 1) != 1.0)
    Fail({t.source, 0, "phase"}, "phase must run from 0 to 1 ({} rows)", z.size());
  for (Eigen::Index i = 1; i < z.size(); ++i)
    if (!(z(i) > z(i - 1))) Fail({t.source, 0, "phase"}, "phase must increase (row {})", i + 1);
  return d;
}

void SaveDemonstration(const std::filesystem::path& file, const Demonstration& demo) {
  WriteCsv(file, ToTable(demo));
}

Demonstration LoadDemonstration(const std::filesystem::path& file) {
  return FromTable(ReadCsv(file));
}

}  // namespace wbmo::retarget
