// Offscreen rendering + ffmpeg: a short replayed log becomes an MP4 with one frame per
// 1/fps of simulated time. Skipped where no offscreen OpenGL context can be made.
#include "wbmo/sim/render.h"

#include <unistd.h>

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wbmo/common/error.h"

namespace wbmo::sim {
namespace {

TEST(Render, WritesAnMp4FromALog) {
  const auto model =
      robot::RobotModel::Load(std::filesystem::path(WBMO_SOURCE_DIR) / "models/icub");
  RolloutLog log;
  log.control_period = 0.01;
  log.planned_steps = 30;
  log.nq = model.nq();
  log.nv = model.nv();
  log.Allocate(static_cast<int>(model.joints().size()));
  log.steps = 30;
  MatRM box(30, 3);
  for (int k = 0; k < log.steps; ++k) {
    log.time[k] = k * log.control_period;
    log.qpos.row(k) = model.home_qpos().transpose();
    box.row(k) << 0.19, 0.0, 0.075 + 0.002 * k;
  }
  // A prop along a path and a caption (what the lift-box task adds: the box, the grasp).
  VideoScene scene;
  scene.prop_mocap = 0;
  scene.prop_path = &box;
  scene.caption = [](int k) { return k >= 15 ? std::string("box grasped") : std::string(); };
  const std::string file =
      ::testing::TempDir() + "wbmo_render_" + std::to_string(::getpid()) + ".mp4";
  VideoOptions o;
  o.width = 320;
  o.height = 240;
  VideoResult r;
  try {
    r = WriteRolloutVideo(model, log, file, scene, o);
  } catch (const Error& e) {
    if (std::string(e.what()).find("OpenGL") != std::string::npos) GTEST_SKIP() << e.what();
    throw;
  }
  EXPECT_EQ(r.frames, 9);  // t = 0 .. 0.29 s at 30 fps
  EXPECT_TRUE(r.backend == "egl" || r.backend == "osmesa") << r.backend;
  ASSERT_TRUE(std::filesystem::exists(file));
  EXPECT_GT(std::filesystem::file_size(file), 1000u);
  std::filesystem::remove(file);
}

TEST(Render, RejectsBadRequests) {
  const auto model =
      robot::RobotModel::Load(std::filesystem::path(WBMO_SOURCE_DIR) / "models/icub");
  RolloutLog log;
  EXPECT_THROW(WriteRolloutVideo(model, log, "/tmp/x.mp4"), Error);  // no tick recorded
  log.control_period = 0.01;
  log.planned_steps = 1;
  log.nq = model.nq();
  log.nv = model.nv();
  log.Allocate(static_cast<int>(model.joints().size()));
  log.steps = 1;
  VideoOptions o;
  o.camera = "no_such_camera";
  EXPECT_THROW(WriteRolloutVideo(model, log, "/tmp/x.mp4", {}, o), Error);
  MatRM short_path(0, 3);
  VideoScene scene;
  scene.prop_mocap = 0;
  scene.prop_path = &short_path;  // fewer rows than ticks
  EXPECT_THROW(WriteRolloutVideo(model, log, "/tmp/x.mp4", scene), Error);
}

}  // namespace
}  // namespace wbmo::sim
