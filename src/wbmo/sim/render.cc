#include "wbmo/sim/render.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <dlfcn.h>

#include <fmt/format.h>

#include "wbmo/common/error.h"

#if __has_include(<EGL/egl.h>)
#include <EGL/egl.h>
#define WBMO_HAVE_EGL 1
#endif
#if __has_include(<GL/osmesa.h>)
#include <GL/osmesa.h>
#define WBMO_HAVE_OSMESA 1
#endif
#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace wbmo::sim {
namespace {

// MuJoCo's default error handler exits the process; while the render context is made,
// errors (e.g. no usable GL loader) become wbmo::Error instead.
void ThrowMujocoError(const char* message) {
  throw Error(fmt::format("MuJoCo renderer: {}", message));
}

}  // namespace

// ---- OpenGL context ---------------------------------------------------------------------------

struct OffscreenRenderer::Gl {
#if defined(__SANITIZE_ADDRESS__)
  // Mesa's drivers leak two small objects per context and are unloaded before LeakSanitizer
  // can name them (<unknown module>): what is allocated while a GL context lives is not
  // reported as a leak. ASan's other checks stay on.
  __lsan::ScopedDisabler leak_reports_off;
#endif
  const char* backend = "none";
#ifdef WBMO_HAVE_EGL
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
#endif
#ifdef WBMO_HAVE_OSMESA
  OSMesaContext osmesa = nullptr;
  std::vector<unsigned char> buffer;
#endif

  // EGL on Mesa's surfaceless platform: no window system, no pbuffer (MuJoCo renders to its
  // own framebuffer object).
  bool TryEgl() {
#ifdef WBMO_HAVE_EGL
    setenv("EGL_PLATFORM", "surfaceless", 0);  // keeps a value the user set
    display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (display == EGL_NO_DISPLAY) return false;
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) {
      display = EGL_NO_DISPLAY;
      return false;
    }
    // Mesa's surfaceless platform may expose no EGLConfig at all; a configless context
    // (EGL_KHR_no_config_context) is enough since MuJoCo renders to its own framebuffer.
    const EGLint attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = static_cast<EGLConfig>(nullptr);  // = EGL_NO_CONFIG_KHR
    EGLint n = 0;
    if (!eglChooseConfig(display, attributes, &config, 1, &n) || n < 1) {
      const char* ext = eglQueryString(display, EGL_EXTENSIONS);
      if (!ext || (!std::strstr(ext, "EGL_KHR_no_config_context") &&
                   !std::strstr(ext, "EGL_MESA_configless_context"))) {
        eglTerminate(display);
        display = EGL_NO_DISPLAY;
        return false;
      }
      config = static_cast<EGLConfig>(nullptr);
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      eglTerminate(display);
      display = EGL_NO_DISPLAY;
      return false;
    }
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT ||
        !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
      eglTerminate(display);
      context = EGL_NO_CONTEXT;
      display = EGL_NO_DISPLAY;
      return false;
    }
    backend = "egl";
    return true;
#else
    return false;
#endif
  }

  bool TryOsMesa(int width, int height) {
#ifdef WBMO_HAVE_OSMESA
    osmesa = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!osmesa) return false;
    buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
    if (!OSMesaMakeCurrent(osmesa, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      OSMesaDestroyContext(osmesa);
      osmesa = nullptr;
      return false;
    }
    backend = "osmesa";
    return true;
#else
    (void)width;
    (void)height;
    return false;
#endif
  }

  ~Gl() {
#ifdef WBMO_HAVE_EGL
    if (context != EGL_NO_CONTEXT) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
    if (display != EGL_NO_DISPLAY) {
      eglTerminate(display);
      eglReleaseThread();  // the thread's EGL state (Mesa allocates it on first use)
    }
#endif
#ifdef WBMO_HAVE_OSMESA
    if (osmesa) OSMesaDestroyContext(osmesa);
#endif
  }
};

OffscreenRenderer::OffscreenRenderer(const mjModel* m, int width, int height)
    : gl_(std::make_unique<Gl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > m->vis.global.offwidth ||
      height > m->vis.global.offheight)
    throw Error(
        fmt::format("video size {}x{} must be positive and fit the model's offscreen buffer {}x{} "
                    "(<visual><global offwidth offheight>)",
                    width, height, m->vis.global.offwidth, m->vis.global.offheight));
  const char* forced = std::getenv("WBMO_GL");  // "egl" or "osmesa" to force one backend
  const std::string force = forced ? forced : "";
  const bool ok =
      (force != "osmesa" && gl_->TryEgl()) || (force != "egl" && gl_->TryOsMesa(width, height));
  if (!ok)
    throw Error(
        "no offscreen OpenGL context: neither EGL (Mesa, EGL_PLATFORM=surfaceless) nor OSMesa "
        "worked (install libegl-mesa0 or libosmesa6)");
  // A private copy of the model with cheaper render settings for software GL (Mesa
  // llvmpipe): no multisampling; the shared model is not touched.
  m_ = mj_copyModel(nullptr, m);
  m_->vis.quality.offsamples = 0;
  mjv_defaultScene(&scn_);
  mjv_defaultCamera(&cam_);
  mjv_defaultOption(&opt_);
  mjr_defaultContext(&con_);
  // MuJoCo looks up eglGetProcAddress before OSMesaGetProcAddress: with libEGL in the process
  // an OSMesa context cannot be used.
  if (std::string(gl_->backend) == "osmesa" && dlsym(RTLD_DEFAULT, "eglGetProcAddress")) {
    mj_deleteModel(m_);
    throw Error(
        "EGL gave no context and the OSMesa fallback cannot work in a process that "
        "links libEGL (MuJoCo would load GL through EGL); set EGL_PLATFORM=surfaceless "
        "or build without libEGL");
  }
  mjv_makeScene(m_, &scn_, 2000);
  // Shadows (the model's 4096^2 map) and the floor reflection cost several times the rest
  // of a software-rendered frame: off.
  scn_.flags[mjRND_SHADOW] = 0;
  scn_.flags[mjRND_REFLECTION] = 0;
  void (*previous)(const char*) = mju_user_error;
  mju_user_error = ThrowMujocoError;
  try {
    mjr_makeContext(m_, &con_, mjFONTSCALE_150);
  } catch (...) {
    mju_user_error = previous;
    mjv_freeScene(&scn_);
    mj_deleteModel(m_);
    throw;
  }
  mju_user_error = previous;
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    mj_deleteModel(m_);
    throw Error("the OpenGL context has no offscreen framebuffer for MuJoCo");
  }
}

OffscreenRenderer::~OffscreenRenderer() {
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
  mj_deleteModel(m_);
}

const char* OffscreenRenderer::backend() const { return gl_->backend; }

void OffscreenRenderer::Render(mjData* d, int camera_id, const std::string& overlay,
                               std::vector<std::uint8_t>* rgb) {
  if (camera_id >= 0) {
    cam_.type = mjCAMERA_FIXED;
    cam_.fixedcamid = camera_id;
  } else {
    // Free camera from the robot's right side, looking at the waist.
    cam_.type = mjCAMERA_FREE;
    for (int i = 0; i < 2; ++i) cam_.lookat[i] = d->qpos[i];
    cam_.lookat[2] = 0.4;
    cam_.distance = 2.0;
    cam_.azimuth = 90.0;
    cam_.elevation = -10.0;
  }
  mjv_updateScene(m_, d, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &scn_, &con_);
  if (!overlay.empty())
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, overlay.c_str(), nullptr, &con_);
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  rgb->resize(row * static_cast<std::size_t>(height_));
  mjr_readPixels(rgb->data(), nullptr, viewport, &con_);
  // OpenGL's first row is the bottom one: flip in place.
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < height_ / 2; ++y) {
    std::uint8_t* a = rgb->data() + row * static_cast<std::size_t>(y);
    std::uint8_t* b = rgb->data() + row * static_cast<std::size_t>(height_ - 1 - y);
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
}

// ---- ffmpeg -----------------------------------------------------------------------------------

VideoWriter::VideoWriter(const std::filesystem::path& file, int width, int height, double fps)
    : file_(file), frame_bytes_(static_cast<std::size_t>(width) * height * 3) {
  // Single quotes in the path would break the shell command.
  if (file.string().find('\'') != std::string::npos)
    throw Error(fmt::format("video path {} must not contain a single quote", file.string()));
  const std::string cmd = fmt::format(
      "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s {}x{} -r {} -i - -an "
      "-vcodec libx264 -pix_fmt yuv420p -preset veryfast -crf 23 '{}'",
      width, height, fps, file.string());
  pipe_ = popen(cmd.c_str(), "w");
  if (!pipe_) throw Error(fmt::format("cannot start ffmpeg for {}", file.string()));
}

VideoWriter::~VideoWriter() {
  if (pipe_) pclose(pipe_);
}

void VideoWriter::Write(const std::vector<std::uint8_t>& rgb) {
  if (!pipe_) throw Error("VideoWriter: already closed");
  if (rgb.size() != frame_bytes_)
    throw Error(
        fmt::format("VideoWriter: frame of {} bytes, expected {}", rgb.size(), frame_bytes_));
  if (std::fwrite(rgb.data(), 1, rgb.size(), pipe_) != rgb.size())
    throw Error(fmt::format("ffmpeg stopped accepting frames for {}", file_.string()));
  ++frames_;
}

void VideoWriter::Close() {
  if (!pipe_) return;
  const int rc = pclose(pipe_);
  pipe_ = nullptr;
  if (rc != 0)
    throw Error(fmt::format("ffmpeg failed writing {} (status {}); is ffmpeg installed?",
                            file_.string(), rc));
}

// ---- Roll-out video ---------------------------------------------------------------------------

VideoResult WriteRolloutVideo(const robot::RobotModel& model, const RolloutLog& log,
                              const std::filesystem::path& file, const VideoScene& scene,
                              const VideoOptions& options) {
  if (log.steps <= 0) throw Error("the roll-out recorded no control tick: nothing to render");
  if (!(options.fps > 0)) throw Error("video fps must be positive");
  const mjModel* m = model.mj();
  int camera = -1;
  if (!options.camera.empty()) {
    camera = mj_name2id(m, mjOBJ_CAMERA, options.camera.c_str());
    if (camera < 0) throw Error(fmt::format("the model has no camera '{}'", options.camera));
  }
  OffscreenRenderer renderer(m, options.width, options.height);
  robot::RobotData data(model);
  mjData* d = data.mj();
  const int prop = scene.prop_path ? scene.prop_mocap : -1;
  if (prop >= m->nmocap || (prop >= 0 && (scene.prop_path->rows() < log.steps ||
                                          scene.prop_path->cols() != 3)))
    throw Error("video: the prop's path does not match the model or the log");

  const auto start = std::chrono::steady_clock::now();
  VideoWriter writer(file, options.width, options.height, options.fps);
  std::vector<std::uint8_t> rgb;
  const double t_end = log.time[log.steps - 1];
  const int n_frames = static_cast<int>(std::floor(t_end * options.fps)) + 1;
  for (int f = 0; f < n_frames; ++f) {
    const double t = f / options.fps;
    const int k = std::min(log.steps - 1, static_cast<int>(std::lround(t / log.control_period)));
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = log.qpos(k, i);
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0.0;
    if (prop >= 0) {
      for (int i = 0; i < 3; ++i) d->mocap_pos[3 * prop + i] = (*scene.prop_path)(k, i);
    }
    mj_forward(m, d);
    std::string text = fmt::format("t = {:.2f} s", log.time[k]);
    if (scene.caption) {
      const std::string caption = scene.caption(k);
      if (!caption.empty()) text += "   " + caption;
    }
    if (k == log.steps - 1 && log.outcome != Outcome::kCompleted)
      text += fmt::format("   {}", OutcomeName(log.outcome));
    renderer.Render(d, camera, text, &rgb);
    writer.Write(rgb);
  }
  writer.Close();
  VideoResult r;
  r.frames = writer.frames();
  r.backend = renderer.backend();
  r.seconds_per_frame =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
      std::max(1, r.frames);
  return r;
}

}  // namespace wbmo::sim
