// Motion capture: wbmo.Recording, wbmo.LiftWindow, read_recording, detect_lifts, lift_windows
// (src/wbmo/mocap/reader.h, recording.h, lift.h).
#include <optional>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "mocap_args.h"
#include "wbmo/common/error.h"
#include "wbmo/mocap/lift.h"
#include "wbmo/mocap/reader.h"

namespace wbmo::python {

using mocap::LiftWindow;
using mocap::Recording;

mocap::SkeletonRoles RolesOf(const Recording& rec, const py::object& roles) {
  if (roles.is_none()) return mocap::DefaultRoles(rec);
  return mocap::LoadRoles(rec, PathArg(roles));
}

mocap::LiftOptions LiftOptionsOf(std::optional<double> max_foot_motion) {
  mocap::LiftOptions o;
  if (max_foot_motion) o.max_foot_motion = *max_foot_motion;
  return o;
}

namespace {

Recording ReadRecordingArgs(const py::object& path, double scale, const std::string& up_axis,
                            std::optional<bool> drop_first_frame,
                            std::optional<double> frame_rate) {
  mocap::BvhOptions bvh;
  bvh.scale = scale;
  bvh.up_axis = up_axis;
  if (drop_first_frame)
    bvh.drop_first_frame =
        *drop_first_frame ? mocap::BvhOptions::DropFirst::kYes : mocap::BvhOptions::DropFirst::kNo;
  const std::string file = PathArg(path);
  Recording rec;
  {
    py::gil_scoped_release release;
    rec = mocap::ReadRecording(file, bvh);
  }
  if (frame_rate) mocap::OverrideFrameRate(&rec, *frame_rate, {file, 0, "frame_rate"});
  return rec;
}

// {segment name: view of its 3 x F (or 4 x F) array}.
template <typename M>
py::dict SegmentArrays(const Recording& rec, const std::vector<M>& arrays, py::handle self) {
  py::dict out;
  for (std::size_t s = 0; s < rec.segments.size(); ++s)
    out[py::str(rec.segments[s].name)] = View(arrays[s], self);
  return out;
}

void BindRecording(py::module_& m) {
  py::class_<Recording>(m, "Recording", R"doc(A motion-capture recording (read_recording).

World convention: right-handed, Z up, metres, seconds (the readers convert BVH Y-up files and
their units). S segments (rigid bodies of the skeleton) over F frames at frame_rate Hz.
Arrays are read-only views into the recording (no copies).)doc")
      .def_readonly("source", &Recording::source, "file it was read from")
      .def_readonly("format", &Recording::format, "'bvh' or 'mvnx'")
      .def_readonly("version", &Recording::version, "MVNX version ('3', '4'); '' for BVH")
      .def_readonly("skeleton", &Recording::skeleton,
                    "detected skeleton: 'xsens23', 'cmu31' or '' (unknown)")
      .def_readonly("label", &Recording::label, "subject label (MVNX) or the file's stem")
      .def_readonly("frame_rate", &Recording::frame_rate,
                    "Hz: the rate the frames are timed at (after a frame_rate override)")
      .def_readonly("file_frame_rate", &Recording::file_frame_rate, "Hz as the file states it")
      .def_property_readonly("frames", &Recording::frames, "number of frames F")
      .def_property_readonly("duration", &Recording::duration, "(F - 1) / frame_rate, s")
      .def_property_readonly(
          "times",
          [](const Recording& r) {
            Eigen::VectorXd t(r.frames());
            for (int k = 0; k < r.frames(); ++k) t[k] = r.time(k);
            return Owned(std::move(t));
          },
          "frame times k / frame_rate (F,), s")
      .def_property_readonly(
          "segments",
          [](const Recording& r) {
            std::vector<std::string> names;
            for (const auto& s : r.segments) names.push_back(s.name);
            return names;
          },
          "segment names, in file order")
      .def_property_readonly(
          "parents",
          [](const Recording& r) {
            py::dict out;
            for (const auto& s : r.segments)
              out[py::str(s.name)] =
                  s.parent < 0
                      ? py::object(py::none())
                      : py::object(py::str(r.segments[static_cast<std::size_t>(s.parent)].name));
            return out;
          },
          "{segment: parent segment name or None for a root}")
      .def_property_readonly(
          "points",
          [](const Recording& r) {
            py::dict out;
            for (const auto& s : r.segments)
              for (const auto& p : s.points)
                out[py::str(s.name + "/" + p.name)] = Eigen::Vector3d(p.offset);
            return out;
          },
          "{'Segment/point': offset (3,) in the segment's frame, m}: MVNX points, BVH End Sites "
          "('Segment/end')")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            const auto& r = self.cast<const Recording&>();
            return SegmentArrays(r, r.position, self);
          },
          "{segment: p_W of its origin, 3 x F array, m}")
      .def_property_readonly(
          "orientations",
          [](py::object self) {
            const auto& r = self.cast<const Recording&>();
            return SegmentArrays(r, r.orientation, self);
          },
          "{segment: unit quaternion (w, x, y, z) segment -> world, 4 x F array}")
      .def_property_readonly(
          "com",
          [](py::object self) -> py::object {
            const auto& r = self.cast<const Recording&>();
            if (!r.has_com()) return py::none();
            return View(r.com, self);
          },
          "whole-body centre of mass from the file, 3 x F array (m), or None (BVH; retarget "
          "computes one with the de Leva body model)")
      .def(
          "position",
          [](py::object self, const std::string& segment) {
            const auto& r = self.cast<const Recording&>();
            const int s = r.FindSegment(segment);
            if (s < 0)
              Fail({r.source.string(), 0, segment}, "no such segment (the segments are {})",
                   r.SegmentList());
            return View(r.position[static_cast<std::size_t>(s)], self);
          },
          py::arg("segment"), "p_W of one segment's origin, 3 x F array (m), a view")
      .def(
          "point",
          [](const Recording& r, const std::string& spec) {
            const mocap::PointRef p = mocap::ResolvePoint(r, spec, {r.source.string(), 0, spec});
            return Owned(mocap::PointTrajectory(r, p));
          },
          py::arg("spec"),
          "p_W of a point 'Segment' or 'Segment/point' over all frames, 3 x F array (m)")
      .def("__repr__", [](const Recording& r) {
        return fmt::format("<wbmo.Recording {} ({} {}{}): {} segments, {} frames at {:g} Hz>",
                           r.label, r.format, r.skeleton.empty() ? "unknown skeleton" : r.skeleton,
                           r.source.empty() ? "" : ", " + r.source.string(), r.segments.size(),
                           r.frames(), r.frame_rate);
      });
}

void BindLiftWindow(py::module_& m) {
  py::class_<LiftWindow>(m, "LiftWindow", R"doc(A lift window of a recording (detect_lifts,
lift_windows): where the person stands, goes down, reaches the lowest hand point and stands
up again. Frames are indices into the recording, times in s.)doc")
      .def_readonly("begin", &LiftWindow::begin, "first frame")
      .def_readonly("end", &LiftWindow::end, "last frame (inclusive)")
      .def_readonly("t0", &LiftWindow::t0, "start, s")
      .def_readonly("t1", &LiftWindow::t1, "end, s")
      .def_property_readonly("duration", &LiftWindow::duration, "t1 - t0, s")
      .def_readonly("lowest", &LiftWindow::lowest, "frame of the picking hand's lowest point")
      .def_readonly("lowest_time", &LiftWindow::lowest_time, "s")
      .def_readonly("lowest_height", &LiftWindow::lowest_height, "m above the feet")
      .def_readonly("picking_hand", &LiftWindow::picking_hand, "'left' or 'right'")
      .def_readonly("manual", &LiftWindow::manual, "given as 'T0:T1'")
      .def_readonly("accepted", &LiftWindow::accepted, "passed every check")
      .def_readonly("reason", &LiftWindow::reason, "why it was rejected ('' when accepted)")
      .def_property_readonly(
          "foot_relocation",
          [](const LiftWindow& w) {
            return std::pair<double, double>(w.foot_relocation[0], w.foot_relocation[1]);
          },
          "(left, right): sole centre, last vs first frame, m")
      .def_property_readonly(
          "foot_excursion",
          [](const LiftWindow& w) {
            return std::pair<double, double>(w.foot_excursion[0], w.foot_excursion[1]);
          },
          "(left, right): largest sole displacement within the window, m")
      .def("describe", &LiftWindow::Describe,
           "one line, e.g. '0.83-2.93 s, right hand lowest 0.25 m at 1.87 s'")
      .def("__repr__", [](const LiftWindow& w) {
        return fmt::format("<wbmo.LiftWindow {}{}>", w.Describe(),
                           w.accepted ? "" : ", rejected: " + w.reason);
      });
}

}  // namespace

void BindMocap(py::module_& m) {
  BindRecording(m);
  BindLiftWindow(m);

  m.def("read_recording", &ReadRecordingArgs, py::arg("path"), py::kw_only(),
        py::arg("scale") = 0.0, py::arg("up_axis") = "auto",
        py::arg("drop_first_frame") = py::none(), py::arg("frame_rate") = py::none(),
        R"doc(Reads a BVH (.bvh) or Xsens MVNX (.mvnx, v3/v4) recording, as `wbmo mocap info` does.

Args:
  path: the file (str or os.PathLike); the extension chooses the reader.
  scale: BVH only, m per file unit; 0 = automatic (CMU skeleton: 0.0254 / 0.45, else 1).
  up_axis: BVH only, 'Y', 'Z' or 'auto' (= Y, the BVH convention).
  drop_first_frame: BVH only; None = automatic (yes for the CMU skeleton's T-pose frame).
  frame_rate: Hz, times the frames at this rate instead of the file's (a manifest's
    frame_rate override); None keeps the file's.

Returns: a wbmo.Recording (segments, positions 3 x F in m, CoM, frame_rate in Hz).
Raises: wbmo.Error naming the file (and line) for a missing, unknown or malformed file.)doc");

  m.def(
      "detect_lifts",
      [](const Recording& rec, const py::object& roles, std::optional<double> max_foot_motion) {
        const mocap::SkeletonRoles r = RolesOf(rec, roles);
        return mocap::DetectLifts(rec, r, LiftOptionsOf(max_foot_motion));
      },
      py::arg("recording"), py::kw_only(), py::arg("roles") = py::none(),
      py::arg("max_foot_motion") = py::none(),
      R"doc(Every candidate lift window of a recording, accepted or not, in time order
(`wbmo mocap lifts`; the detection of src/wbmo/mocap/lift.h).

Args:
  recording: a wbmo.Recording.
  roles: skeleton roles YAML file, or None for the detected skeleton's defaults.
  max_foot_motion: m; a foot relocated further than this is a step (rejected). Default 0.05.

Returns: list of wbmo.LiftWindow (empty when the hands never go low).)doc");

  m.def(
      "lift_windows",
      [](const Recording& rec, const std::string& spec, const py::object& roles,
         std::optional<double> max_foot_motion) {
        const ErrorContext where{"", 0, "--window"};  // the CLI's context, the CLI's message
        const mocap::SkeletonRoles r = RolesOf(rec, roles);
        return mocap::SelectLifts(rec, r, mocap::ParseWindowSpec(spec, where),
                                  LiftOptionsOf(max_foot_motion), where);
      },
      py::arg("recording"), py::arg("spec") = "auto", py::kw_only(), py::arg("roles") = py::none(),
      py::arg("max_foot_motion") = py::none(),
      R"doc(The lift windows a window spec selects, as `wbmo retarget --window SPEC` does.

Args:
  recording: a wbmo.Recording.
  spec: 'auto' (every accepted detected lift), 'auto@T' (the accepted lift containing time T,
    s) or 'T0:T1' (the given window in s; it must pass the same checks).
  roles, max_foot_motion: as for detect_lifts.

Returns: list of accepted wbmo.LiftWindow (at least one).
Raises: wbmo.Error when nothing is selected (no lift, only rejected ones with their reasons,
  no lift at T, a rejected manual window) or the spec is malformed.)doc");
}

}  // namespace wbmo::python
