// Offscreen rendering of a roll-out to MP4 (MuJoCo 2.2.2 renderer, no window).
//
// OpenGL context: EGL on Mesa's surfaceless platform first (EGL_PLATFORM=surfaceless is set
// for this process when the variable is unset), OSMesa (software) as the fallback. Frames
// are raw RGB piped to `ffmpeg` (libx264, yuv420p), which must be on PATH.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "wbmo/robot/robot_data.h"
#include "wbmo/robot/robot_model.h"
#include "wbmo/sim/log.h"

namespace wbmo::sim {

struct VideoOptions {
  int width = 640;              // pixels (at most the model's visual/global offwidth)
  int height = 480;             // pixels (at most offheight)
  double fps = 30.0;            // frames per simulated second (real time)
  std::string camera = "side";  // MJCF camera name; "" = a free camera tracking the waist
};

// One OpenGL context + MuJoCo render context for one model; not thread-safe (one thread).
class OffscreenRenderer {
 public:
  // Throws wbmo::Error if neither EGL nor OSMesa gives a context, or the size exceeds the
  // model's offscreen buffer.
  OffscreenRenderer(const mjModel* m, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders the state in d (kinematics must be current, e.g. after mj_forward) seen from
  // MJCF camera `camera_id` (-1: free camera looking at the waist from the side), with
  // `overlay` text in the top-left corner. rgb: width * height * 3 bytes, top row first.
  void Render(mjData* d, int camera_id, const std::string& overlay, std::vector<std::uint8_t>* rgb);

  const char* backend() const;  // "egl" or "osmesa"
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  mjModel* m_ = nullptr;  // private copy with render settings for software GL
  int width_, height_;
  mjvScene scn_;
  mjvCamera cam_;
  mjvOption opt_;
  mjrContext con_;
};

// Raw RGB frames -> `ffmpeg` -> MP4.
class VideoWriter {
 public:
  // Starts ffmpeg writing `file`; throws wbmo::Error if it cannot be started.
  VideoWriter(const std::filesystem::path& file, int width, int height, double fps);
  ~VideoWriter();  // closes (errors ignored; call Close() to see them)
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void Write(const std::vector<std::uint8_t>& rgb);
  // Finishes the file; throws wbmo::Error if ffmpeg failed.
  void Close();
  int frames() const { return frames_; }

 private:
  std::FILE* pipe_ = nullptr;
  std::filesystem::path file_;
  std::size_t frame_bytes_;
  int frames_ = 0;
};

struct VideoResult {
  int frames = 0;
  double seconds_per_frame = 0.0;  // wall time of render + encode, s
  std::string backend;
};

// What a task adds to the replay of its roll-out: a prop (a mocap body, e.g. the box) along a
// recorded path, and a caption per tick.
struct VideoScene {
  int prop_mocap = -1;               // index into mjData::mocap_pos; -1: no prop
  const MatRM* prop_path = nullptr;  // its position per control tick (3 columns, world, m)
  std::function<std::string(int k)> caption;  // text after the time at tick k; may be empty
};

// Replays a roll-out log (qpos per control tick, the tick nearest each frame time) and writes
// it as an MP4: the side camera follows the robot; the overlay shows the time, the scene's
// caption and the outcome.
VideoResult WriteRolloutVideo(const robot::RobotModel& model, const RolloutLog& log,
                              const std::filesystem::path& file, const VideoScene& scene = {},
                              const VideoOptions& options = {});

}  // namespace wbmo::sim
