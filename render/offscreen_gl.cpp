#include "render/offscreen_gl.hpp"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace magnav::render {

// The two providers share one shape: open, make current, resolve function names, close.
struct OffscreenGl::Provider {
  virtual ~Provider() = default;
  static void* get_proc(const char* name);
  static Provider* current;
  virtual void* proc(const char* name) = 0;
  virtual bool make_current() = 0;
};

OffscreenGl::Provider* OffscreenGl::Provider::current = nullptr;
void* OffscreenGl::Provider::get_proc(const char* name) { return current ? current->proc(name) : nullptr; }

namespace {

// OSMesa: constants from GL/osmesa.h, functions resolved from libOSMesa at run time.
constexpr int kOsmesaFormat = 0x22, kOsmesaRgba = 0x1908, kOsmesaDepthBits = 0x30, kOsmesaProfile = 0x33,
              kOsmesaCoreProfile = 0x34, kOsmesaMajor = 0x36, kOsmesaMinor = 0x37;

struct OsmesaProvider : OffscreenGl::Provider {
  using CreateFn = void* (*)(const int*, void*);
  using MakeCurrentFn = unsigned char (*)(void*, void*, unsigned, int, int);
  using DestroyFn = void (*)(void*);
  using ProcFn = void* (*)(const char*);
  void* lib = nullptr;
  void* ctx = nullptr;
  DestroyFn destroy = nullptr;
  ProcFn get = nullptr;
  MakeCurrentFn make_current_fn = nullptr;
  std::vector<unsigned char> buffer = std::vector<unsigned char>(16 * 16 * 4);

  bool open(std::string& why) {
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
      if ((lib = dlopen(name, RTLD_NOW | RTLD_LOCAL)) != nullptr) break;
    }
    if (!lib) return why = "libOSMesa not found (Debian: libosmesa6)", false;
    auto create = reinterpret_cast<CreateFn>(dlsym(lib, "OSMesaCreateContextAttribs"));
    auto make_current = reinterpret_cast<MakeCurrentFn>(dlsym(lib, "OSMesaMakeCurrent"));
    destroy = reinterpret_cast<DestroyFn>(dlsym(lib, "OSMesaDestroyContext"));
    get = reinterpret_cast<ProcFn>(dlsym(lib, "OSMesaGetProcAddress"));
    if (!create || !make_current || !destroy || !get) return why = "libOSMesa lacks OSMesaCreateContextAttribs", false;
    const int attribs[] = {kOsmesaFormat,
                           kOsmesaRgba,
                           kOsmesaDepthBits,
                           24,
                           kOsmesaProfile,
                           kOsmesaCoreProfile,
                           kOsmesaMajor,
                           3,
                           kOsmesaMinor,
                           3,
                           0};
    ctx = create(attribs, nullptr);
    if (!ctx) return why = "OSMesa could not create a 3.3 core context", false;
    make_current_fn = make_current;
    if (!this->make_current()) return why = "OSMesaMakeCurrent failed", false;
    return true;
  }
  void* proc(const char* name) override { return get(name); }
  // The real target is our framebuffer object; this small buffer only satisfies OSMesa.
  bool make_current() override { return make_current_fn(ctx, buffer.data(), GL_UNSIGNED_BYTE, 16, 16) != 0; }
  ~OsmesaProvider() override {
    if (ctx && destroy) destroy(ctx);
    // libOSMesa stays loaded: unloading Mesa while LLVM threads linger is not worth it.
  }
};

// EGL on Mesa's surfaceless platform: no window system, no pbuffer.
constexpr int kEglPlatformSurfaceless = 0x31DD, kEglNone = 0x3038, kEglRenderableType = 0x3040, kEglOpenglBit = 0x0008,
              kEglSurfaceType = 0x3033, kEglOpenglApi = 0x30A2, kEglContextMajor = 0x3098, kEglContextMinor = 0x30FB,
              kEglProfileMask = 0x30FD, kEglCoreBit = 0x1;

struct EglProvider : OffscreenGl::Provider {
  using GetPlatformDisplayFn = void* (*)(unsigned, void*, const int*);
  using InitFn = unsigned (*)(void*, int*, int*);
  using ChooseFn = unsigned (*)(void*, const int*, void**, int, int*);
  using BindApiFn = unsigned (*)(unsigned);
  using CreateCtxFn = void* (*)(void*, void*, void*, const int*);
  using MakeCurrentFn = unsigned (*)(void*, void*, void*, void*);
  using ProcFn = void* (*)(const char*);
  using DestroyCtxFn = unsigned (*)(void*, void*);
  void* lib = nullptr;
  void* dpy = nullptr;
  void* ctx = nullptr;
  ProcFn get = nullptr;
  MakeCurrentFn make_current_fn = nullptr;
  DestroyCtxFn destroy = nullptr;

  bool open(std::string& why) {
    for (const char* name : {"libEGL.so.1", "libEGL.so"}) {
      if ((lib = dlopen(name, RTLD_NOW | RTLD_LOCAL)) != nullptr) break;
    }
    if (!lib) return why = "libEGL not found (Debian: libegl1)", false;
    get = reinterpret_cast<ProcFn>(dlsym(lib, "eglGetProcAddress"));
    destroy = reinterpret_cast<DestroyCtxFn>(dlsym(lib, "eglDestroyContext"));
    if (!get) return why = "libEGL lacks eglGetProcAddress", false;
    auto platform_display = reinterpret_cast<GetPlatformDisplayFn>(get("eglGetPlatformDisplayEXT"));
    auto init = reinterpret_cast<InitFn>(dlsym(lib, "eglInitialize"));
    auto choose = reinterpret_cast<ChooseFn>(dlsym(lib, "eglChooseConfig"));
    auto bind_api = reinterpret_cast<BindApiFn>(dlsym(lib, "eglBindAPI"));
    auto create = reinterpret_cast<CreateCtxFn>(dlsym(lib, "eglCreateContext"));
    auto make_current = reinterpret_cast<MakeCurrentFn>(dlsym(lib, "eglMakeCurrent"));
    if (!platform_display || !init || !choose || !bind_api || !create || !make_current) {
      return why = "EGL lacks the surfaceless platform extension", false;
    }
    dpy = platform_display(kEglPlatformSurfaceless, nullptr, nullptr);
    int major = 0, minor = 0;
    if (!dpy || !init(dpy, &major, &minor)) return why = "EGL surfaceless display did not initialise", false;
    const int cfg_attribs[] = {kEglRenderableType, kEglOpenglBit, kEglSurfaceType, 0, kEglNone};
    void* config = nullptr;
    int n = 0;
    if (!choose(dpy, cfg_attribs, &config, 1, &n) || n < 1) return why = "EGL has no OpenGL config", false;
    if (!bind_api(kEglOpenglApi)) return why = "EGL cannot bind the OpenGL API", false;
    const int ctx_attribs[] = {kEglContextMajor, 3, kEglContextMinor, 3, kEglProfileMask, kEglCoreBit, kEglNone};
    ctx = create(dpy, config, nullptr, ctx_attribs);
    if (!ctx) return why = "EGL could not create a 3.3 core context", false;
    make_current_fn = make_current;
    if (!this->make_current()) return why = "eglMakeCurrent (surfaceless) failed", false;
    return true;
  }
  void* proc(const char* name) override { return get(name); }
  bool make_current() override { return make_current_fn(dpy, nullptr, nullptr, ctx) != 0; }
  // The display is shared by every context on it (eglGetPlatformDisplay returns the same
  // one), so only this context goes; terminating the display would end the others too.
  ~EglProvider() override {
    if (dpy && ctx && destroy) {
      if (make_current_fn) make_current_fn(dpy, nullptr, nullptr, nullptr);
      destroy(dpy, ctx);
    }
  }
};

}  // namespace

std::unique_ptr<OffscreenGl> OffscreenGl::create(int width, int height, int samples) {
  std::unique_ptr<OffscreenGl> gl(new OffscreenGl());
  gl->width_ = width;
  gl->height_ = height;
  std::string reasons;
  auto try_provider = [&](auto provider, const char* label) {
    std::string why;
    if (!provider->open(why)) {
      reasons += std::string(reasons.empty() ? "" : "; ") + label + ": " + why;
      return false;
    }
    Provider::current = provider.get();
    gl->provider_impl_ = std::move(provider);
    gl->provider_ = label;
    return true;
  };
  // MAGNAV_GL_PROVIDER=egl (or osmesa) picks one provider, to test each path.
  const char* only = std::getenv("MAGNAV_GL_PROVIDER");
  const bool osmesa = !only || std::string(only) == "osmesa", egl = !only || std::string(only) == "egl";
  if (!(osmesa && try_provider(std::make_unique<OsmesaProvider>(), "OSMesa")) &&
      !(egl && try_provider(std::make_unique<EglProvider>(), "EGL surfaceless"))) {
    if (reasons.empty()) reasons = std::string("MAGNAV_GL_PROVIDER=") + only + " names no provider (osmesa, egl)";
    throw std::runtime_error("no off-screen OpenGL: " + reasons);
  }
  if (const char* missing = gl->gl_.load(&Provider::get_proc)) {
    throw std::runtime_error(gl->provider_ + " context lacks " + missing);
  }
  GLint major = 0, minor = 0;
  gl->gl_.GetIntegerv(GL_MAJOR_VERSION, &major);
  gl->gl_.GetIntegerv(GL_MINOR_VERSION, &minor);
  const char* version = reinterpret_cast<const char*>(gl->gl_.GetString(GL_VERSION));
  gl->version_ = version ? version : "?";
  if (major < 3 || (major == 3 && minor < 3)) {
    throw std::runtime_error(gl->provider_ + " gives OpenGL " + gl->version_ + "; the renderer needs 3.3 core");
  }
  gl->make_framebuffers(samples);
  return gl;
}

void OffscreenGl::make_framebuffers(int samples) {
  const GlApi& g = gl_;
  // One sample: draw straight into a plain framebuffer and skip the resolve, which on
  // llvmpipe costs as much as drawing the frame.
  multisampled_ = samples > 1;
  if (!multisampled_) samples = 0;
  g.GenRenderbuffers(1, &color_rb_);
  g.BindRenderbuffer(GL_RENDERBUFFER, color_rb_);
  g.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width_, height_);
  g.GenRenderbuffers(1, &depth_rb_);
  g.BindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
  g.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, width_, height_);  // stencil: shadows
  g.GenFramebuffers(1, &msaa_fbo_);
  g.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
  g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  if (g.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("multisampled framebuffer incomplete");
  }
  g.GenRenderbuffers(1, &resolve_rb_);
  g.BindRenderbuffer(GL_RENDERBUFFER, resolve_rb_);
  g.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA8, width_, height_);
  g.GenFramebuffers(1, &resolve_fbo_);
  g.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_rb_);
  if (g.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("resolve framebuffer incomplete");
  }
}

void OffscreenGl::make_current() {
  if (Provider::current == provider_impl_.get()) return;
  if (!provider_impl_->make_current()) throw std::runtime_error(provider_ + ": could not make the context current");
  Provider::current = provider_impl_.get();
}

void OffscreenGl::begin_frame() {
  make_current();
  gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  gl_.Viewport(0, 0, width_, height_);
}

cv::Mat OffscreenGl::read_bgr(bool drawn_upside_down) {
  const GlApi& g = gl_;
  if (multisampled_) {
    g.BindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    g.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    g.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  g.BindFramebuffer(GL_READ_FRAMEBUFFER, multisampled_ ? resolve_fbo_ : msaa_fbo_);
  // BGRA is llvmpipe's own layout for an RGBA8 buffer: read as it is stored, then one
  // pass drops the alpha (and, unless drawn upside down, flips the rows).
  cv::Mat bgra(height_, width_, CV_8UC4);
  g.PixelStorei(GL_PACK_ALIGNMENT, 1);
  g.ReadPixels(0, 0, width_, height_, GL_BGRA, GL_UNSIGNED_BYTE, bgra.data);
  cv::Mat bgr;
  cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
  if (!drawn_upside_down) cv::flip(bgr, bgr, 0);  // GL's first row is the bottom one
  return bgr;
}

OffscreenGl::~OffscreenGl() {
  if (provider_impl_) {
    if (provider_impl_->make_current()) Provider::current = provider_impl_.get();
    gl_.DeleteFramebuffers(1, &msaa_fbo_);
    gl_.DeleteFramebuffers(1, &resolve_fbo_);
    gl_.DeleteRenderbuffers(1, &color_rb_);
    gl_.DeleteRenderbuffers(1, &depth_rb_);
    gl_.DeleteRenderbuffers(1, &resolve_rb_);
    Provider::current = nullptr;
  }
}

}  // namespace magnav::render
