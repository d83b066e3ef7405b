#include "wbmo/mocap/bvh.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "wbmo/common/error.h"
#include "wbmo/mocap/numbers.h"
#include "wbmo/mocap/skeleton.h"

namespace wbmo::mocap {
namespace {

enum class Channel { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot };

const char* ChannelName(Channel c) {
  static const char* kNames[] = {"Xposition", "Yposition", "Zposition",
                                 "Xrotation", "Yrotation", "Zrotation"};
  return kNames[static_cast<int>(c)];
}

struct BvhJoint {
  std::string name;
  int parent = -1;
  int line = 0;
  Vec3 offset = Vec3::Zero();
  bool have_offset = false;
  bool have_channels = false;
  std::vector<Channel> channels;
  int first_value = 0;  // index of its first channel in a frame line
  bool has_end = false;
  Vec3 end_offset = Vec3::Zero();
};

struct Tok {
  std::string text;
  int line;
};

class Lexer {
 public:
  Lexer(std::istream& in, std::string file) : in_(in), file_(std::move(file)) {}

  // Next whitespace-separated token of the hierarchy; empty at end of file.
  Tok Next() {
    while (pos_ >= tokens_.size()) {
      std::string line;
      if (!std::getline(in_, line)) return {"", line_};
      ++line_;
      tokens_.clear();
      pos_ = 0;
      std::istringstream ss(line);
      std::string t;
      while (ss >> t) tokens_.push_back(t);
    }
    return {tokens_[pos_++], line_};
  }
  // Rest of the current line (after the tokens consumed so far).
  bool AtLineEnd() const { return pos_ >= tokens_.size(); }
  int line() const { return line_; }
  std::istream& stream() { return in_; }
  const std::string& file() const { return file_; }

 private:
  std::istream& in_;
  std::string file_;
  std::vector<std::string> tokens_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

[[noreturn]] void FailAt(const Lexer& lex, int line, const std::string& what) {
  throw Error({lex.file(), std::max(1, line), ""}, what);
}

Tok Require(Lexer& lex, const char* what) {
  Tok t = lex.Next();
  if (t.text.empty())
    FailAt(lex, t.line,
           fmt::format("file ends inside the HIERARCHY, expected {} (truncated?)", what));
  return t;
}

double ParseNumber(const Lexer& lex, const Tok& t, const char* what) {
  std::vector<double> v;
  const NumberParse r = ParseNumbers(t.text, &v);
  if (!r.ok || v.size() != 1)
    FailAt(lex, t.line, fmt::format("{}: expected a finite number, got '{}'", what, t.text));
  return v[0];
}

Vec3 ParseOffset(Lexer& lex, const std::string& joint) {
  Vec3 o;
  for (int k = 0; k < 3; ++k)
    o(k) = ParseNumber(lex, Require(lex, "an OFFSET value"), ("OFFSET of " + joint).c_str());
  return o;
}

// Parses a ROOT/JOINT block after its name token; returns the joint index. `depth` is 1 for
// the ROOT; deeper than kMaxBvhDepth is an error (the recursion stays bounded).
int ParseJoint(Lexer& lex, std::vector<BvhJoint>* joints, const std::string& name, int parent,
               int line, int depth) {
  if (depth > kMaxBvhDepth)
    FailAt(lex, line,
           fmt::format("joint '{}': nested deeper than {} levels (a human skeleton has about 10)",
                       name, kMaxBvhDepth));
  const int index = static_cast<int>(joints->size());
  joints->push_back({});
  (*joints)[index].name = name;
  (*joints)[index].parent = parent;
  (*joints)[index].line = line;
  Tok t = Require(lex, "'{'");
  if (t.text != "{")
    FailAt(lex, t.line, fmt::format("joint '{}': expected '{{', got '{}'", name, t.text));
  for (;;) {
    t = Require(lex, "'}'");
    BvhJoint& j = (*joints)[index];
    if (t.text == "}") {
      if (!j.have_offset) FailAt(lex, j.line, fmt::format("joint '{}' has no OFFSET", name));
      if (!j.have_channels)
        FailAt(lex, j.line,
               fmt::format("joint '{}' has no CHANNELS line (expected e.g. 'CHANNELS 3 Zrotation "
                           "Yrotation Xrotation' before its block ends at line {})",
                           name, t.line));
      return index;
    }
    if (t.text == "OFFSET") {
      j.offset = ParseOffset(lex, name);
      j.have_offset = true;
    } else if (t.text == "CHANNELS") {
      const Tok n = Require(lex, "the channel count");
      const double count = ParseNumber(lex, n, "CHANNELS count");
      if (count < 0 || count > 6 || count != std::floor(count))
        FailAt(lex, n.line,
               fmt::format("joint '{}': CHANNELS count must be 0..6, got '{}'", name, n.text));
      j.channels.clear();
      for (int k = 0; k < static_cast<int>(count); ++k) {
        const Tok c = Require(lex, "a channel name");
        static const std::pair<const char*, Channel> kNames[] = {
            {"Xposition", Channel::kXpos}, {"Yposition", Channel::kYpos},
            {"Zposition", Channel::kZpos}, {"Xrotation", Channel::kXrot},
            {"Yrotation", Channel::kYrot}, {"Zrotation", Channel::kZrot}};
        bool found = false;
        for (const auto& [s, ch] : kNames)
          if (c.text == s) {
            j.channels.push_back(ch);
            found = true;
          }
        if (!found)
          FailAt(lex, c.line,
                 fmt::format("joint '{}': unknown channel '{}' ({} of {}; expected X/Y/Z + "
                             "position/rotation)",
                             name, c.text, k + 1, n.text));
      }
      j.have_channels = true;
    } else if (t.text == "JOINT") {
      const Tok n = Require(lex, "a joint name");
      ParseJoint(lex, joints, n.text, index, t.line, depth + 1);
    } else if (t.text == "End") {
      const Tok site = Require(lex, "'Site'");
      if (site.text != "Site") FailAt(lex, site.line, "expected 'End Site'");
      Tok b = Require(lex, "'{'");
      if (b.text != "{") FailAt(lex, b.line, "End Site: expected '{'");
      b = Require(lex, "OFFSET");
      if (b.text != "OFFSET")
        FailAt(lex, b.line, fmt::format("End Site of '{}': expected OFFSET", name));
      const Vec3 o = ParseOffset(lex, name + " End Site");
      b = Require(lex, "'}'");
      if (b.text != "}") FailAt(lex, b.line, "End Site: expected '}'");
      if ((*joints)[index].has_end)
        FailAt(lex, site.line, fmt::format("joint '{}' has more than one End Site", name));
      (*joints)[index].has_end = true;
      (*joints)[index].end_offset = o;
    } else {
      FailAt(lex, t.line,
             fmt::format("joint '{}': unexpected '{}' (expected OFFSET, CHANNELS, JOINT, End Site "
                         "or '}}')",
                         name, t.text));
    }
  }
}

Mat3 AxisRotation(Channel c, double deg) {
  const double a = deg * std::numbers::pi / 180.0;
  switch (c) {
    case Channel::kXrot:
      return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
    case Channel::kYrot:
      return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix();
    default:
      return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
  }
}

// Reads "Key: value" where key may be two words ("Frame Time:").
std::string ValueAfter(const std::string& line, const std::string& key) {
  const auto p = line.find(key);
  if (p == std::string::npos) return "";
  std::string v = line.substr(p + key.size());
  const auto b = v.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = v.find_last_not_of(" \t\r");
  return v.substr(b, e - b + 1);
}

// A parsed HIERARCHY: the joints, parents before children, and the length of a frame line.
struct Hierarchy {
  std::vector<BvhJoint> joints;
  int values_per_frame = 0;
};

// HIERARCHY, one ROOT and the MOTION keyword; each joint's first value in a frame line;
// joint names unique.
Hierarchy ReadHierarchy(Lexer& lex) {
  Hierarchy h;
  std::vector<BvhJoint>& joints = h.joints;
  Tok t = lex.Next();
  if (t.text != "HIERARCHY")
    FailAt(lex, t.line,
           t.text.empty() ? "empty file: expected HIERARCHY"
                          : "expected HIERARCHY, got '" + t.text + "'");
  t = Require(lex, "ROOT");
  if (t.text != "ROOT") FailAt(lex, t.line, fmt::format("expected ROOT, got '{}'", t.text));
  const Tok root_name = Require(lex, "the root joint name");
  ParseJoint(lex, &joints, root_name.text, -1, t.line, 1);
  t = lex.Next();
  if (t.text == "ROOT") FailAt(lex, t.line, "more than one ROOT: not supported");
  if (t.text != "MOTION")
    FailAt(lex, t.line,
           t.text.empty() ? "no MOTION section (truncated?)"
                          : fmt::format("expected MOTION, got '{}'", t.text));
  for (auto& j : joints) {
    j.first_value = h.values_per_frame;
    h.values_per_frame += static_cast<int>(j.channels.size());
  }
  for (std::size_t a = 0; a < joints.size(); ++a)
    for (std::size_t b = a + 1; b < joints.size(); ++b)
      if (joints[a].name == joints[b].name)
        FailAt(lex, joints[b].line, fmt::format("duplicate joint name '{}'", joints[b].name));
  return h;
}

// The non-blank lines after MOTION, numbered on from the lexer's last line.
class MotionLines {
 public:
  explicit MotionLines(Lexer& lex) : in_(lex.stream()), lineno_(lex.line()) {}
  // Next non-blank line into line(); false at end of file.
  bool Next() {
    while (std::getline(in_, line_)) {
      ++lineno_;
      if (line_.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
  }
  const std::string& line() const { return line_; }
  int lineno() const { return lineno_; }

 private:
  std::istream& in_;
  std::string line_;
  int lineno_;
};

// "Frames: N" and "Frame Time: dt".
struct MotionHeader {
  long frames = 0;
  int frames_line = 0;  // line of "Frames:"
  double dt = 0.0;      // s
};

// Reads and checks "Frames: N" and "Frame Time: dt" after MOTION.
MotionHeader ReadMotionHeader(const Lexer& lex, MotionLines* lines) {
  MotionHeader header;
  if (!lines->Next() || lines->line().find("Frames:") == std::string::npos)
    FailAt(lex, lines->lineno(), "expected 'Frames: <count>' after MOTION");
  header.frames_line = lines->lineno();
  const std::string nstr = ValueAfter(lines->line(), "Frames:");
  char* end = nullptr;
  header.frames = std::strtol(nstr.c_str(), &end, 10);
  if (nstr.empty() || *end != '\0' || header.frames <= 0 || header.frames > kMaxBvhFrames)
    FailAt(
        lex, lines->lineno(),
        fmt::format("Frames: expected a positive integer up to {}, got '{}'", kMaxBvhFrames, nstr));
  if (!lines->Next() || lines->line().find("Frame Time:") == std::string::npos)
    FailAt(lex, lines->lineno(), "expected 'Frame Time: <seconds>' after Frames");
  const std::string dts = ValueAfter(lines->line(), "Frame Time:");
  header.dt = std::strtod(dts.c_str(), &end);
  const double min_dt = 1.0 / kMaxFrameRate;
  if (dts.empty() || *end != '\0' || !(header.dt >= min_dt && header.dt <= 1.0))
    FailAt(lex, lines->lineno(),
           fmt::format("Frame Time: expected a positive number of seconds in [{:g}, 1] (at most "
                       "{:g} frames/s, at least 1), got '{}'",
                       min_dt, kMaxFrameRate, dts));
  return header;
}

// The frame lines' values, frame after frame, and the line of each frame.
struct Frames {
  std::vector<double> values;  // values_per_frame per frame
  std::vector<int> lines;
};

// Reads exactly header.frames frame lines, each with one finite value per channel and its
// rotations within +-kMaxBvhAngle.
Frames ReadFrames(const Lexer& lex, const Hierarchy& h, const MotionHeader& header,
                  MotionLines* lines) {
  const std::vector<BvhJoint>& joints = h.joints;
  const long nframes = header.frames;
  // Joint and channel of each value of a frame line (for the range checks).
  std::vector<std::pair<int, Channel>> value_channel;
  for (std::size_t j = 0; j < joints.size(); ++j)
    for (Channel c : joints[j].channels) value_channel.emplace_back(static_cast<int>(j), c);

  Frames frames;
  std::vector<double>& values = frames.values;
  values.reserve(static_cast<std::size_t>(std::min(nframes, 100000L)) * h.values_per_frame);
  long read = 0;
  while (lines->Next()) {
    const int lineno = lines->lineno();
    if (read == nframes)
      FailAt(
          lex, lineno,
          fmt::format("more frame lines than 'Frames: {}' (line {})", nframes, header.frames_line));
    const std::size_t before = values.size();
    const NumberParse r = ParseNumbers(lines->line(), &values);
    if (!r.ok)
      FailAt(lex, lineno,
             fmt::format("frame {}: value {} is {} ('{}')", read + 1, r.bad_index + 1,
                         r.not_finite ? "not finite" : "not a number", r.bad_token));
    const std::size_t n = values.size() - before;
    if (n != static_cast<std::size_t>(h.values_per_frame))
      FailAt(lex, lineno,
             fmt::format("frame {}: expected {} values (one per channel), got {}", read + 1,
                         h.values_per_frame, n));
    for (std::size_t k = 0; k < n; ++k) {
      const auto [j, c] = value_channel[k];
      const double x = values[before + k];
      if (c >= Channel::kXrot && std::abs(x) > kMaxBvhAngle)
        FailAt(lex, lineno,
               fmt::format("frame {}: value {} ({} {}) is {:g} degrees, outside +-{:g} (10 turns)",
                           read + 1, k + 1, joints[j].name, ChannelName(c), x, kMaxBvhAngle));
    }
    frames.lines.push_back(lineno);
    ++read;
  }
  if (read < nframes)
    FailAt(lex, lines->lineno(),
           fmt::format("file ends after {} of the {} frames announced at line {} (truncated?)",
                       read, nframes, header.frames_line));
  return frames;
}

// A recording of the file with its frame rate and one segment per joint, its skeleton
// detected; no frames yet.
Recording StartRecording(const std::filesystem::path& file, const std::vector<BvhJoint>& joints,
                         double dt) {
  Recording rec;
  rec.source = file;
  rec.format = "bvh";
  rec.label = file.stem().string();
  rec.frame_rate = 1.0 / dt;
  rec.file_frame_rate = rec.frame_rate;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    Segment s;
    s.name = joints[j].name;
    s.parent = joints[j].parent;
    s.id = static_cast<int>(j) + 1;
    rec.segments.push_back(s);
  }
  rec.skeleton = DetectSkeleton(rec);
  return rec;
}

// From the file's units and axes to wbmo's: p_W = scale * (C * p_file).
struct Conversion {
  double scale = 1.0;  // m per file unit
  Mat3 C;              // file axes -> wbmo axes
  int first = 0;       // frames dropped at the start (0 or 1)
};

// What the options (and, for their automatic values, the CMU skeleton) ask for.
Conversion ResolveConversion(const std::filesystem::path& file, const BvhOptions& options,
                             bool cmu) {
  Conversion conv;
  conv.scale = options.scale > 0.0 ? options.scale : (cmu ? kCmuUnit : 1.0);
  if (options.scale < 0.0 || !std::isfinite(options.scale))
    Fail({file.string(), 0, "scale"}, "scale must be positive, got {}", options.scale);
  Mat3& C = conv.C;
  C = Mat3::Identity();
  if (options.up_axis == "Y" || options.up_axis == "y" || options.up_axis == "auto") {
    C << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // (x, y, z)_file -> (z, x, y)
  } else if (options.up_axis != "Z" && options.up_axis != "z") {
    Fail({file.string(), 0, "up_axis"}, "up axis must be Y, Z or auto, got '{}'", options.up_axis);
  }
  const bool drop = options.drop_first_frame == BvhOptions::DropFirst::kYes ||
                    (options.drop_first_frame == BvhOptions::DropFirst::kAuto && cmu);
  conv.first = drop ? 1 : 0;
  return conv;
}

// Local rotation and origin of a joint from its OFFSET and its channels' values `v` (one frame).
void ComputeLocalTransform(const BvhJoint& bj, const double* v, Mat3* R_out, Vec3* tr_out) {
  Mat3 R = Mat3::Identity();
  Vec3 tr = bj.offset;
  for (std::size_t c = 0; c < bj.channels.size(); ++c) {
    const double x = v[bj.first_value + c];
    switch (bj.channels[c]) {
      case Channel::kXpos:
        tr.x() += x;
        break;
      case Channel::kYpos:
        tr.y() += x;
        break;
      case Channel::kZpos:
        tr.z() += x;
        break;
      default:
        R = R * AxisRotation(bj.channels[c], x);
    }
  }
  *R_out = R;
  *tr_out = tr;
}

// Forward kinematics of every frame into rec's positions and orientations (F kept frames);
// every frame, the dropped one too, is checked against kMaxDistance.
void ComputePoses(const Lexer& lex, const Hierarchy& h, const Frames& frames,
                  const Conversion& conv, int F, Recording* rec) {
  const std::vector<BvhJoint>& joints = h.joints;
  const double scale = conv.scale;
  const Mat3& C = conv.C;
  const int first = conv.first;
  const int J = static_cast<int>(joints.size());
  rec->position.assign(J, Eigen::Matrix3Xd(3, F));
  rec->orientation.assign(J, Eigen::Matrix4Xd(4, F));
  std::vector<Mat3> Rg(J);
  std::vector<Vec3> pg(J);
  // f < 0 is the dropped frame.
  for (int f = -first; f < F; ++f) {
    const double* v =
        frames.values.data() + static_cast<std::size_t>(f + first) * h.values_per_frame;
    for (int j = 0; j < J; ++j) {
      const BvhJoint& bj = joints[j];
      Mat3 R;
      Vec3 tr;
      ComputeLocalTransform(bj, v, &R, &tr);
      if (bj.parent < 0) {
        Rg[j] = R;
        pg[j] = tr;
      } else {
        Rg[j] = Rg[bj.parent] * R;
        pg[j] = pg[bj.parent] + Rg[bj.parent] * tr;
      }
      const Vec3 p_W = scale * (C * pg[j]);
      const double distance = p_W.stableNorm();
      if (!(distance <= kMaxDistance))
        FailAt(lex, frames.lines[static_cast<std::size_t>(f + first)],
               fmt::format("frame {}: joint '{}' is {:.3g} m from the origin (at most {:g} m; "
                           "check the values and the unit, --scale)",
                           f + first + 1, bj.name, distance, kMaxDistance));
      if (f < 0) continue;
      rec->position[j].col(f) = p_W;
      const Quat q(C * Rg[j] * C.transpose());
      rec->orientation[j].col(f) << q.w(), q.x(), q.y(), q.z();
    }
  }
}

}  // namespace

Recording ReadBvh(const std::filesystem::path& file, const BvhOptions& options) {
  std::ifstream in(file);
  if (!in) Fail({file.string(), 0, ""}, "cannot open file");
  Lexer lex(in, file.string());

  // The file: HIERARCHY, MOTION header and frame lines, each checked as it is read.
  const Hierarchy h = ReadHierarchy(lex);
  MotionLines lines(lex);
  const MotionHeader header = ReadMotionHeader(lex, &lines);
  const Frames frames = ReadFrames(lex, h, header, &lines);

  // The recording's segments and skeleton, and the conversion the options ask for.
  Recording rec = StartRecording(file, h.joints, header.dt);
  const Conversion conv = ResolveConversion(file, options, rec.skeleton == "cmu31");
  const int F = static_cast<int>(header.frames) - conv.first;
  if (F <= 0)
    FailAt(lex, header.frames_line, "no frame left after dropping the first (T-pose) frame");

  // End Sites as points "end", then the poses of every kept frame.
  for (std::size_t j = 0; j < h.joints.size(); ++j)
    if (h.joints[j].has_end)
      rec.segments[j].points.push_back({"end", conv.scale * (conv.C * h.joints[j].end_offset)});
  ComputePoses(lex, h, frames, conv, F, &rec);
  ValidateRecording(rec);
  return rec;
}

}  // namespace wbmo::mocap
