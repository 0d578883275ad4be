// An off-screen OpenGL 3.3 core context with its own multisampled framebuffer, on a
// machine with no display and no GPU. Providers, in order: OSMesa (Mesa's software
// rasteriser, llvmpipe), then EGL on Mesa's surfaceless platform (OSMesa is gone from
// Mesa 25.1 on). Both are loaded with dlopen, so a missing one is a message, not a link
// error. A context older than 3.3 is refused, never silently used.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "render/gl_api.hpp"

namespace magnav::render {

class OffscreenGl {
 public:
  // Throws std::runtime_error with every provider's reason when none works.
  // samples: MSAA samples per pixel; 1 draws without anti-aliasing and without the resolve.
  static std::unique_ptr<OffscreenGl> create(int width, int height, int samples = 4);
  ~OffscreenGl();
  OffscreenGl(const OffscreenGl&) = delete;
  OffscreenGl& operator=(const OffscreenGl&) = delete;

  const GlApi& gl() const { return gl_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const std::string& provider() const { return provider_; }  // "OSMesa" or "EGL surfaceless"
  const std::string& version() const { return version_; }

  // Several contexts may live at once; GL calls go to the current one. begin_frame()
  // makes this one current; code that touches GL objects outside a frame calls this first.
  void make_current();
  // Makes the context current and binds its framebuffer as the render target.
  void begin_frame();
  // Resolves the samples and reads the image back as BGR, top row first (GL is y-up).
  // `drawn_upside_down`: the frame was drawn with y flipped (its first GL row is the image's
  // top), so the rows need no flip on the way out: one pass less over the image.
  cv::Mat read_bgr(bool drawn_upside_down = false);

  // OSMesa or EGL behind one face (defined in offscreen_gl.cpp).
  struct Provider;

 private:
  OffscreenGl() = default;
  void make_framebuffers(int samples);

  std::unique_ptr<Provider> provider_impl_;
  GlApi gl_;
  int width_ = 0, height_ = 0;
  std::string provider_, version_;
  GLuint msaa_fbo_ = 0, resolve_fbo_ = 0, color_rb_ = 0, depth_rb_ = 0, resolve_rb_ = 0;
  bool multisampled_ = true;  // false: one sample, msaa_fbo_ is read directly
};

}  // namespace magnav::render
