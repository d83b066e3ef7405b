#include "wbmo/mocap/mvnx.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>

#include "wbmo/common/error.h"
#include "wbmo/mocap/numbers.h"
#include "wbmo/mocap/skeleton.h"
#include "wbmo/mocap/xml_reader.h"

namespace wbmo::mocap {
namespace {

using Token = XmlReader::Token;

// Parses the text of the current element into `out`, demanding `expected` values
// (any of `expected` when several are allowed); returns where the element starts.
ErrorContext ReadNumbers(XmlReader& xml, std::vector<double>* out,
                         std::vector<std::size_t> expected, const std::string& frame_label) {
  const ErrorContext where = xml.Where();
  const std::string element = xml.name();
  const std::string text = xml.ReadText();
  const std::size_t before = out->size();
  const NumberParse r = ParseNumbers(text, out);
  const std::string in_frame = frame_label.empty() ? "" : " in " + frame_label;
  if (!r.ok)
    Fail(where, "value {}{} is {} ('{}')", r.bad_index + 1, in_frame,
         r.not_finite ? "not finite" : "not a number", r.bad_token);
  const std::size_t n = out->size() - before;
  for (std::size_t e : expected)
    if (n == e) return where;
  std::string want;
  for (std::size_t i = 0; i < expected.size(); ++i)
    want += (i ? " or " : "") + std::to_string(expected[i]);
  Fail(where, "expected {} values{}, got {}", want, in_frame, n);
}

// A number attribute; nullopt when absent.
std::optional<double> NumberAttribute(const XmlReader& xml, const std::string& key,
                                      const char* expected) {
  const std::string* v = xml.Attribute(key);
  if (!v) return std::nullopt;
  char* end = nullptr;
  const double x = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || !std::isfinite(x))
    Fail(xml.Where(), "attribute {}=\"{}\": expected {}", key, *v, expected);
  return x;
}

double ParseFrameRate(const XmlReader& xml) {
  const char* expected = "a number of Hz in (0, 1000]";
  const std::optional<double> hz = NumberAttribute(xml, "frameRate", expected);
  if (!hz) Fail(xml.Where(), "missing attribute 'frameRate'");
  if (!(*hz > 0.0 && *hz <= kMaxFrameRate))
    Fail(xml.Where(), "attribute frameRate=\"{}\": expected {}", *xml.Attribute("frameRate"),
         expected);
  return *hz;
}

// segmentCount="N" (optional): a non-negative integer; -1 when absent.
long SegmentCountAttribute(const XmlReader& xml) {
  const char* expected = "a non-negative integer";
  const std::optional<double> n = NumberAttribute(xml, "segmentCount", expected);
  if (!n) return -1;
  if (*n < 0 || *n != std::floor(*n) || *n > 1e6)
    Fail(xml.Where(), "attribute segmentCount=\"{}\": expected {}", *xml.Attribute("segmentCount"),
         expected);
  return static_cast<long>(*n);
}

// A 3-vector within kMaxDistance of the origin, else an error at `where`.
void RequireNear(const ErrorContext& where, const double* v, const std::string& what,
                 const char* from = "the origin") {
  const double d = Vec3(v[0], v[1], v[2]).stableNorm();
  if (!(d <= kMaxDistance))
    Fail(where, "{} is {:.3g} m from {} (at most {:g} m)", what, d, from, kMaxDistance);
}

struct Builder {
  Recording rec;
  std::vector<std::pair<std::string, std::string>> joints;  // (parent segment, child segment)
  std::vector<double> ori, pos, com;
  int frames = 0;
  int frames_skipped = 0;
  std::map<std::string, int> skipped_types;
  int com_frames = 0;
  int frames_line = 0;
  std::optional<double> last_time;  // ms, of the last normal frame
};

void ReadSegments(XmlReader& xml, Builder* b) {
  while (xml.Next() == Token::kStart) {
    if (xml.name() != "segment") {
      xml.Skip();
      continue;
    }
    Segment seg;
    const std::string* label = xml.Attribute("label");
    if (!label || label->empty()) Fail(xml.Where(), "segment without a label attribute");
    seg.name = *label;
    if (b->rec.FindSegment(seg.name) >= 0)
      Fail(xml.Where(), "duplicate segment label '{}'", seg.name);
    seg.id = static_cast<int>(b->rec.segments.size()) + 1;
    if (const std::string* id = xml.Attribute("id")) {
      char* end = nullptr;
      const long v = std::strtol(id->c_str(), &end, 10);
      if (id->empty() || *end != '\0' || v < 1 || v > 1000000)
        Fail(xml.Where(), "attribute id=\"{}\": expected a positive integer", *id);
      seg.id = static_cast<int>(v);
    }
    while (xml.Next() == Token::kStart) {
      if (xml.name() != "points") {
        xml.Skip();
        continue;
      }
      while (xml.Next() == Token::kStart) {
        if (xml.name() != "point") {
          xml.Skip();
          continue;
        }
        SegmentPoint pt;
        const std::string* pl = xml.Attribute("label");
        if (!pl) Fail(xml.Where(), "point without a label attribute");
        pt.name = *pl;
        bool have_pos = false;
        while (xml.Next() == Token::kStart) {
          if (xml.name() != "pos_s") {
            xml.Skip();
            continue;
          }
          std::vector<double> v;
          const ErrorContext at = ReadNumbers(xml, &v, {3}, "");
          RequireNear(at, v.data(), "point '" + pt.name + "'", "its segment's origin");
          pt.offset = Vec3(v[0], v[1], v[2]);
          have_pos = true;
        }
        if (!have_pos) Fail(xml.Where(), "point '{}' has no <pos_s>", pt.name);
        seg.points.push_back(pt);
      }
    }
    b->rec.segments.push_back(std::move(seg));
  }
}

void ReadJoints(XmlReader& xml, Builder* b) {
  while (xml.Next() == Token::kStart) {
    if (xml.name() != "joint") {
      xml.Skip();
      continue;
    }
    std::string c1, c2;
    while (xml.Next() == Token::kStart) {
      if (xml.name() == "connector1") {
        c1 = xml.ReadText();
      } else if (xml.name() == "connector2") {
        c2 = xml.ReadText();
      } else {
        xml.Skip();
      }
    }
    auto seg_of = [](const std::string& c) { return c.substr(0, c.find('/')); };
    if (c1.empty() || c2.empty())
      Fail(xml.Where(), "joint needs <connector1> and <connector2> (Segment/point)");
    b->joints.emplace_back(seg_of(c1), seg_of(c2));
  }
}

void ReadFrame(XmlReader& xml, Builder* b) {
  const std::size_t S = b->rec.segments.size();
  const std::string* type = xml.Attribute("type");
  const std::string* index = xml.Attribute("index");
  if (!type) Fail(xml.Where(), "frame without a type attribute");
  if (*type != "normal") {
    ++b->frames_skipped;
    ++b->skipped_types[*type];
    xml.Skip();
    return;
  }
  if (S == 0) Fail(xml.Where(), "frame before any <segments> definition");
  const std::string label = fmt::format("frame index={}", index ? *index : "?");
  const ErrorContext frame_where = xml.Where();
  // Times (ms) of the normal frames strictly increase: a repeated or reordered frame is an error.
  if (const std::optional<double> time = NumberAttribute(xml, "time", "a finite number of ms")) {
    if (b->last_time && !(*time > *b->last_time))
      Fail(frame_where,
           "{}: time {:g} ms is not after the previous frame's {:g} ms (times must "
           "strictly increase)",
           label, *time, *b->last_time);
    b->last_time = time;
  }
  bool have_ori = false, have_pos = false, have_com = false;
  while (xml.Next() == Token::kStart) {
    if (xml.name() == "orientation") {
      const std::size_t first = b->ori.size();
      const ErrorContext at = ReadNumbers(xml, &b->ori, {4 * S}, label);
      for (std::size_t s = 0; s < S; ++s) {
        const double n = Eigen::Map<const Eigen::Vector4d>(&b->ori[first + 4 * s]).stableNorm();
        if (!(std::abs(n - 1.0) <= 1e-3))
          Fail(at, "segment '{}', frame {}: orientation is not a unit quaternion (norm {})",
               b->rec.segments[s].name, b->frames, n);
      }
      have_ori = true;
    } else if (xml.name() == "position") {
      const std::size_t first = b->pos.size();
      const ErrorContext at = ReadNumbers(xml, &b->pos, {3 * S}, label);
      for (std::size_t s = 0; s < S; ++s)
        RequireNear(at, &b->pos[first + 3 * s],
                    fmt::format("segment '{}' in {}", b->rec.segments[s].name, label));
      have_pos = true;
    } else if (xml.name() == "centerOfMass") {
      std::vector<double> v;
      const ErrorContext at = ReadNumbers(xml, &v, {3, 9}, label);
      RequireNear(at, v.data(), "the centre of mass in " + label);
      b->com.insert(b->com.end(), v.begin(), v.begin() + 3);
      have_com = true;
    } else {
      xml.Skip();
    }
  }
  if (!have_ori) Fail(frame_where, "{} has no <orientation>", label);
  if (!have_pos) Fail(frame_where, "{} has no <position>", label);
  if (have_com) ++b->com_frames;
  const bool consistent = have_com ? b->com_frames == b->frames + 1 : b->com_frames == 0;
  if (!consistent)
    Fail(frame_where, "{}: <centerOfMass> must be in every normal frame or in none", label);
  ++b->frames;
}

void ReadFrames(XmlReader& xml, Builder* b) {
  b->frames_line = xml.line();
  const long count = SegmentCountAttribute(xml);
  if (count >= 0 && static_cast<std::size_t>(count) != b->rec.segments.size())
    Fail(xml.Where(), "segmentCount=\"{}\" but <segments> holds {}", count, b->rec.segments.size());
  while (xml.Next() == Token::kStart) {
    if (xml.name() != "frame") {
      xml.Skip();
      continue;
    }
    ReadFrame(xml, b);
  }
}

}  // namespace

Recording ReadMvnx(const std::filesystem::path& file) {
  XmlReader xml(file);
  Builder b;
  b.rec.source = file;
  b.rec.format = "mvnx";
  if (xml.Next() != Token::kStart) {
    std::error_code ec;
    const bool empty = std::filesystem::file_size(file, ec) == 0;
    Fail({file.string(), std::max(1, xml.line()), ""}, "{}: expected an <mvnx> root element",
         empty ? "empty file" : "no XML element (not an MVNX file?)");
  }
  if (xml.name() != "mvnx")
    Fail(xml.Where(), "not an MVNX file: the root element is <{}>, expected <mvnx>", xml.name());
  const std::string* version = xml.Attribute("version");
  b.rec.version = version ? *version : "";
  if (b.rec.version != "3" && b.rec.version != "4")
    Fail(xml.Where(), "unsupported MVNX version \"{}\" (expected 3 or 4)", b.rec.version);
  bool have_subject = false;
  ErrorContext root_where = xml.Where();
  while (xml.Next() == Token::kStart) {
    if (xml.name() != "subject") {
      xml.Skip();
      continue;
    }
    if (have_subject) Fail(xml.Where(), "more than one <subject>: not supported");
    have_subject = true;
    root_where = xml.Where();
    b.rec.frame_rate = ParseFrameRate(xml);
    const long segment_count = SegmentCountAttribute(xml);
    const ErrorContext subject_where = xml.Where();
    b.rec.file_frame_rate = b.rec.frame_rate;
    const std::string* label = xml.Attribute("label");
    b.rec.label = label ? *label : file.stem().string();
    while (xml.Next() == Token::kStart) {
      if (xml.name() == "segments") {
        ReadSegments(xml, &b);
      } else if (xml.name() == "joints") {
        ReadJoints(xml, &b);
      } else if (xml.name() == "frames") {
        ReadFrames(xml, &b);
      } else {
        xml.Skip();
      }
    }
    if (segment_count >= 0 && static_cast<std::size_t>(segment_count) != b.rec.segments.size())
      Fail(subject_where, "segmentCount=\"{}\" but <segments> holds {}", segment_count,
           b.rec.segments.size());
  }
  if (xml.Next() != Token::kEof) Fail(xml.Where(), "content after the </mvnx> root element");
  if (!have_subject) Fail(root_where, "no <subject> element");
  if (b.rec.segments.empty()) Fail(root_where, "no <segments> in <subject>");
  if (b.frames == 0) {
    std::string types;
    for (const auto& [t, n] : b.skipped_types)
      types += fmt::format("{}{} x{}", types.empty() ? "" : ", ", t, n);
    Fail({file.string(), b.frames_line, "<frames>"}, "no frame of type \"normal\" (found {})",
         types.empty() ? "no frames at all" : types);
  }

  // Parents from the joints (connector1 = parent side).
  for (const auto& [parent, child] : b.joints) {
    const int p = b.rec.FindSegment(parent);
    const int c = b.rec.FindSegment(child);
    if (p < 0 || c < 0)
      Fail({file.string(), 0, "<joints>"}, "joint connects unknown segment '{}'",
           p < 0 ? parent : child);
    if (p == c) continue;
    b.rec.segments[c].parent = p;
  }

  const int S = static_cast<int>(b.rec.segments.size());
  const int F = b.frames;
  // Copy into per-segment tracks, releasing each flat buffer as soon as it is used.
  b.rec.position.assign(S, Eigen::Matrix3Xd(3, F));
  for (int f = 0; f < F; ++f)
    for (int s = 0; s < S; ++s) {
      const std::size_t po = static_cast<std::size_t>(f) * 3 * S + 3 * s;
      b.rec.position[s].col(f) << b.pos[po], b.pos[po + 1], b.pos[po + 2];
    }
  std::vector<double>().swap(b.pos);
  b.rec.orientation.assign(S, Eigen::Matrix4Xd(4, F));
  for (int f = 0; f < F; ++f)
    for (int s = 0; s < S; ++s) {
      const std::size_t oo = static_cast<std::size_t>(f) * 4 * S + 4 * s;
      b.rec.orientation[s].col(f) << b.ori[oo], b.ori[oo + 1], b.ori[oo + 2], b.ori[oo + 3];
    }
  std::vector<double>().swap(b.ori);
  if (b.com_frames > 0) b.rec.com = Eigen::Map<const Eigen::Matrix3Xd>(b.com.data(), 3, F);
  b.rec.skeleton = DetectSkeleton(b.rec);
  ValidateRecording(b.rec);
  return std::move(b.rec);
}

void WriteMvnx(const std::filesystem::path& file, const Recording& rec) {
  ValidateRecording(rec);
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  if (!out) Fail({file.string(), 0, ""}, "cannot write file");
  auto esc = [](const std::string& s) {
    std::string o;
    for (char c : s) {
      switch (c) {
        case '<':
          o += "&lt;";
          break;
        case '>':
          o += "&gt;";
          break;
        case '&':
          o += "&amp;";
          break;
        case '"':
          o += "&quot;";
          break;
        default:
          o.push_back(c);
      }
    }
    return o;
  };
  const int S = static_cast<int>(rec.segments.size());
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<mvnx version=\"4\">\n";
  out << "\t<comment>written by wbmo from " << esc(rec.source.filename().string())
      << "</comment>\n";
  out << "\t<subject label=\"" << esc(rec.label) << "\" frameRate=\""
      << FormatNumber(rec.frame_rate) << "\" segmentCount=\"" << S << "\">\n";
  out << "\t\t<segments>\n";
  for (const auto& seg : rec.segments) {
    out << "\t\t\t<segment label=\"" << esc(seg.name) << "\" id=\"" << seg.id << "\">\n";
    out << "\t\t\t\t<points>\n";
    for (const auto& pt : seg.points)
      out << "\t\t\t\t\t<point label=\"" << esc(pt.name) << "\"><pos_s>"
          << FormatNumber(pt.offset.x()) << ' ' << FormatNumber(pt.offset.y()) << ' '
          << FormatNumber(pt.offset.z()) << "</pos_s></point>\n";
    out << "\t\t\t\t</points>\n\t\t\t</segment>\n";
  }
  out << "\t\t</segments>\n\t\t<joints>\n";
  for (const auto& seg : rec.segments) {
    if (seg.parent < 0) continue;
    const std::string j = "j" + seg.name;
    out << "\t\t\t<joint label=\"" << esc(j) << "\"><connector1>"
        << esc(rec.segments[seg.parent].name + "/" + j) << "</connector1><connector2>"
        << esc(seg.name + "/" + j) << "</connector2></joint>\n";
  }
  out << "\t\t</joints>\n\t\t<frames segmentCount=\"" << S << "\">\n";
  for (int f = 0; f < rec.frames(); ++f) {
    out << "\t\t\t<frame time=\"" << std::llround(1000.0 * f / rec.frame_rate) << "\" index=\"" << f
        << "\" type=\"normal\">\n\t\t\t\t<orientation>";
    for (int s = 0; s < S; ++s)
      for (int k = 0; k < 4; ++k)
        out << (s || k ? " " : "") << FormatNumber(rec.orientation[s](k, f));
    out << "</orientation>\n\t\t\t\t<position>";
    for (int s = 0; s < S; ++s)
      for (int k = 0; k < 3; ++k) out << (s || k ? " " : "") << FormatNumber(rec.position[s](k, f));
    out << "</position>\n";
    if (rec.has_com())
      out << "\t\t\t\t<centerOfMass>" << FormatNumber(rec.com(0, f)) << ' '
          << FormatNumber(rec.com(1, f)) << ' ' << FormatNumber(rec.com(2, f))
          << "</centerOfMass>\n";
    out << "\t\t\t</frame>\n";
  }
  out << "\t\t</frames>\n\t</subject>\n</mvnx>\n";
  if (!out) Fail({file.string(), 0, ""}, "write failed");
}

}  // namespace wbmo::mocap
