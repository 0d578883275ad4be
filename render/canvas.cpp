#include "render/canvas.hpp"

#include "core/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <tuple>

#include <ft2build.h>
#include FT_FREETYPE_H
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace magnav::render {

// A glyph as FreeType hinted and rendered it at one pixel size.
struct Glyph {
  long advance_26_6 = 0;  // 1/64 px
  int left = 0, top = 0;
  cv::Mat coverage;  // 8-bit
};

// The faces, and each glyph rendered once: a video's HUD writes the same few strings every
// frame, and FreeType's hinting interpreter would run for each of their glyphs each time.
struct Font::Impl {
  FT_Library lib = nullptr;
  FT_Face regular = nullptr, bold = nullptr;
  std::mutex mutex;  // FreeType faces and the cache are not for two threads at once
  std::map<std::tuple<char32_t, unsigned, bool>, std::optional<Glyph>> glyphs;

  FT_Face face_at(unsigned px, bool is_bold) {
    FT_Face f = is_bold ? bold : regular;
    FT_Set_Pixel_Sizes(f, 0, px);
    return f;
  }
  // Empty where the face has no such glyph.
  const std::optional<Glyph>& glyph(char32_t cp, unsigned px, bool is_bold) {
    auto [it, added] = glyphs.try_emplace({cp, px, is_bold});
    if (!added) return it->second;
    FT_Face f = face_at(px, is_bold);
    if (FT_Load_Char(f, cp, FT_LOAD_RENDER) != 0) return it->second;
    const FT_GlyphSlot g = f->glyph;
    Glyph out;
    out.advance_26_6 = g->advance.x;
    out.left = g->bitmap_left, out.top = g->bitmap_top;
    out.coverage = cv::Mat(static_cast<int>(g->bitmap.rows), static_cast<int>(g->bitmap.width), CV_8UC1);
    for (unsigned row = 0; row < g->bitmap.rows; ++row)
      for (unsigned col = 0; col < g->bitmap.width; ++col)
        out.coverage.at<uint8_t>(static_cast<int>(row), static_cast<int>(col)) =
            g->bitmap.buffer[row * static_cast<unsigned>(g->bitmap.pitch) + col];
    it->second = std::move(out);
    return it->second;
  }
};

namespace {

// UTF-8 to code points (the figures use degree, plus-minus, middle dot and Greek).
std::vector<char32_t> decode_utf8(const std::string& s) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    int n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : 4;
    char32_t cp = n == 1 ? c : n == 2 ? (c & 0x1F) : n == 3 ? (c & 0x0F) : (c & 0x07);
    for (int k = 1; k < n && i + static_cast<std::size_t>(k) < s.size(); ++k)
      cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(cp);
    i += static_cast<std::size_t>(n);
  }
  return out;
}

FT_Face open_face(FT_Library lib, const char* file) {
  FT_Face face = nullptr;
  if (FT_New_Face(lib, file, 0, &face) != 0) {
    throw std::runtime_error(std::string("cannot load font ") + file + " (Debian: fonts-dejavu-core)");
  }
  return face;
}

std::string hex(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// Sub-pixel coordinates for OpenCV's anti-aliased drawing (4 fractional bits).
constexpr int kShift = 4;
cv::Point fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16))};
}

}  // namespace

std::shared_ptr<Font> Font::load_default() {
  std::shared_ptr<Font> f(new Font());
  f->impl_ = std::make_unique<Impl>();
  if (FT_Init_FreeType(&f->impl_->lib) != 0) throw std::runtime_error("FreeType did not initialise");
  const char* dir = std::getenv("MAGNAV_FONT_DIR");
  const std::string base = dir ? dir : "/usr/share/fonts/truetype/dejavu";
  f->impl_->regular = open_face(f->impl_->lib, (base + "/DejaVuSans.ttf").c_str());
  f->impl_->bold = open_face(f->impl_->lib, (base + "/DejaVuSans-Bold.ttf").c_str());
  return f;
}

Font::~Font() {
  if (!impl_) return;
  if (impl_->regular) FT_Done_Face(impl_->regular);
  if (impl_->bold) FT_Done_Face(impl_->bold);
  if (impl_->lib) FT_Done_FreeType(impl_->lib);
}

double Font::text_width(const std::string& s, double size_px, bool bold) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto px = static_cast<unsigned>(std::lround(size_px));
  double w = 0;
  for (char32_t cp : decode_utf8(s)) {
    if (const auto& g = impl_->glyph(cp, px, bold)) w += static_cast<double>(g->advance_26_6) / 64.0;
  }
  return w;
}

cv::Mat Font::render(const std::string& s, double size_px, bool bold, int& ascent) const {
  const int w = static_cast<int>(std::ceil(text_width(s, size_px, bold))) + 2;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto px = static_cast<unsigned>(std::lround(size_px));
  const FT_Face face = impl_->face_at(px, bold);
  ascent = static_cast<int>(face->size->metrics.ascender / 64);
  const int descent = static_cast<int>(-face->size->metrics.descender / 64);
  cv::Mat out = cv::Mat::zeros(ascent + descent + 1, std::max(w, 1), CV_8UC1);
  int pen = 0;
  for (char32_t cp : decode_utf8(s)) {
    const auto& g = impl_->glyph(cp, px, bold);
    if (!g) continue;
    for (int row = 0; row < g->coverage.rows; ++row) {
      for (int col = 0; col < g->coverage.cols; ++col) {
        const int x = pen + g->left + col, y = ascent - g->top + row;
        if (x < 0 || y < 0 || x >= out.cols || y >= out.rows) continue;
        uint8_t& p = out.at<uint8_t>(y, x);
        p = std::max(p, g->coverage.at<uint8_t>(row, col));
      }
    }
    pen += static_cast<int>(g->advance_26_6 / 64);
  }
  return out;
}

void Canvas::rect(const cv::Rect2d& r, Rgb c, double alpha) {
  fill_polygon({{r.x, r.y}, {r.x + r.width, r.y}, {r.x + r.width, r.y + r.height}, {r.x, r.y + r.height}}, c, alpha);
}

void Canvas::rect_outline(const cv::Rect2d& r, Rgb c, double w) {
  polyline({{r.x, r.y}, {r.x + r.width, r.y}, {r.x + r.width, r.y + r.height}, {r.x, r.y + r.height}, {r.x, r.y}}, c,
           w);
}

RasterCanvas::RasterCanvas(int w, int h, std::shared_ptr<Font> font, Rgb bg)
    : Canvas(std::move(font)), img_(h, w, CV_8UC3, cv::Scalar(bg.b, bg.g, bg.r)) {}

void RasterCanvas::draw_polyline(const std::vector<cv::Point2d>& pts, Rgb c, double width, bool dashed) {
  const cv::Scalar col(c.b, c.g, c.r);
  const int t = std::max(1, static_cast<int>(std::lround(width)));
  const double dash = 6.0 * width, gap = 4.0 * width;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (!dashed) {
      cv::line(img_, fixed(pts[i - 1]), fixed(pts[i]), col, t, cv::LINE_AA, kShift);
      continue;
    }
    const cv::Point2d d = pts[i] - pts[i - 1];
    const double len = std::hypot(d.x, d.y);
    for (double s = 0; s < len; s += dash + gap) {
      const double e = std::min(len, s + dash);
      cv::line(img_, fixed(pts[i - 1] + d * (s / len)), fixed(pts[i - 1] + d * (e / len)), col, t, cv::LINE_AA, kShift);
    }
  }
}

void RasterCanvas::draw_fill_polygon(const std::vector<cv::Point2d>& pts, Rgb c, double alpha) {
  std::vector<cv::Point> p;
  for (const auto& q : pts) p.push_back(fixed(q));
  const cv::Scalar col(c.b, c.g, c.r);
  if (alpha >= 1.0) {
    cv::fillPoly(img_, std::vector<std::vector<cv::Point>>{p}, col, cv::LINE_AA, kShift);
    return;
  }
  // Blend only the polygon's bounds (a pixel more for the anti-aliased edge): outside them
  // the layer equals the image and blending would give it back unchanged.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& q : pts)
    x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
  const cv::Rect bounds =
      cv::Rect(cv::Point(static_cast<int>(std::floor(x0)) - 2, static_cast<int>(std::floor(y0)) - 2),
               cv::Point(static_cast<int>(std::ceil(x1)) + 3, static_cast<int>(std::ceil(y1)) + 3)) &
      cv::Rect(0, 0, img_.cols, img_.rows);
  if (bounds.empty()) return;
  cv::Mat roi = img_(bounds);
  cv::Mat layer = roi.clone();
  const cv::Point offset(-bounds.x * 16, -bounds.y * 16);
  for (cv::Point& q : p) q += offset;
  cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{p}, col, cv::LINE_AA, kShift);
  cv::addWeighted(layer, alpha, roi, 1.0 - alpha, 0.0, roi);
}

namespace {
struct TextBox {
  double x0, x1, y0, y1;
};
}  // namespace

// The text's box from its anchor, width and the font's ascent and descent (DejaVu Sans:
// 0.93 and 0.24 of the size, the cap height 0.73: the box is taken from the glyphs'
// visible part, 0.76 up and 0.24 down), rotated for vertical text.
static TextBox text_box(const Canvas& c, cv::Point2d anchor, const std::string& s, double size_px, Align a,
                        bool vertical, bool bold) {
  const double w = s.empty() ? 0.0 : c.text_width(s, size_px, bold), up = 0.76 * size_px, down = 0.24 * size_px;
  const double along0 = a == Align::left ? 0.0 : a == Align::center ? -w / 2 : -w;
  if (!vertical) return {anchor.x + along0, anchor.x + along0 + w, anchor.y - up, anchor.y + down};
  // Reading upward: along the text is -y, the glyphs' "up" is -x.
  return {anchor.x - up, anchor.x + down, anchor.y - along0 - w, anchor.y - along0};
}

void Canvas::text(cv::Point2d anchor, const std::string& s, double size_px, Rgb c, Align a, bool vertical, bool bold) {
  const TextBox b = text_box(*this, anchor, s, size_px, a, vertical, bold);
  constexpr double kSlackPx = 0.5;
  if (!s.empty() && (b.x0 < -kSlackPx || b.y0 < -kSlackPx || b.x1 > width() + kSlackPx || b.y1 > height() + kSlackPx)) {
    note_layout_issue("text \"" + s + "\" leaves the canvas (" + std::to_string(static_cast<int>(b.x0)) + ".." +
                      std::to_string(static_cast<int>(b.x1)) + " x " + std::to_string(static_cast<int>(b.y0)) + ".." +
                      std::to_string(static_cast<int>(b.y1)) + " on " + std::to_string(width()) + " x " +
                      std::to_string(height()) + ")");
  }
  if (!s.empty()) drawn_texts_.push_back({b.x0, b.x1, b.y0, b.y1, s});
  draw_text(anchor, s, size_px, c, a, vertical, bold);
}

std::vector<std::string> Canvas::overlapping_texts() const {
  constexpr double kOverlapPx = 1.0;
  std::vector<std::string> out;
  for (std::size_t i = 0; i < drawn_texts_.size(); ++i) {
    for (std::size_t j = i + 1; j < drawn_texts_.size(); ++j) {
      const DrawnText &a = drawn_texts_[i], &b = drawn_texts_[j];
      const double dx = std::min(a.x1, b.x1) - std::max(a.x0, b.x0), dy = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
      if (dx > kOverlapPx && dy > kOverlapPx) out.push_back("text \"" + a.text + "\" overlaps \"" + b.text + "\"");
    }
  }
  return out;
}

namespace {

// "a line 3..1204 x 40..90": where the points of a mark lie, for a layout issue.
bool points_leave(const std::vector<cv::Point2d>& pts, int w, int h, std::string& where) {
  constexpr double kSlackPx = 1.0;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const cv::Point2d& q : pts) {
    if (!std::isfinite(q.x) || !std::isfinite(q.y)) continue;
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  }
  if (x0 > x1 || (x0 >= -kSlackPx && y0 >= -kSlackPx && x1 <= w + kSlackPx && y1 <= h + kSlackPx)) return false;
  where = std::to_string(static_cast<int>(x0)) + ".." + std::to_string(static_cast<int>(x1)) + " x " +
          std::to_string(static_cast<int>(y0)) + ".." + std::to_string(static_cast<int>(y1)) + " on " +
          std::to_string(w) + " x " + std::to_string(h);
  return true;
}

}  // namespace

void Canvas::polyline(const std::vector<cv::Point2d>& pts, Rgb c, double width_px, bool dashed) {
  if (std::string where; points_leave(pts, width(), height(), where))
    note_layout_issue("a line leaves the canvas (" + where + ")");
  draw_polyline(pts, c, width_px, dashed);
}

void Canvas::fill_polygon(const std::vector<cv::Point2d>& pts, Rgb c, double alpha) {
  if (std::string where; points_leave(pts, width(), height(), where))
    note_layout_issue("a shape leaves the canvas (" + where + ")");
  draw_fill_polygon(pts, c, alpha);
}

cv::Point2d Canvas::anchor_inside(cv::Point2d anchor, const std::string& s, double size_px, Align a, bool vertical,
                                  bool bold) const {
  const TextBox b = text_box(*this, anchor, s, size_px, a, vertical, bold);
  const auto shift = [](double lo, double hi, double limit) {
    return lo < 0.0 ? -lo : hi > limit ? std::max(limit - hi, -lo) : 0.0;
  };
  return {anchor.x + shift(b.x0, b.x1, width()), anchor.y + shift(b.y0, b.y1, height())};
}

double Canvas::size_to_fit(const std::string& s, double size_px, double max_width_px, bool bold) const {
  // Glyph widths are hinted to whole pixels, so the width is only nearly proportional to
  // the size: scaled down until it fits.
  double size = size_px;
  for (int i = 0; i < 8; ++i) {
    const double w = text_width(s, size, bold);
    if (w <= max_width_px || w <= 0.0) break;
    size *= 0.99 * max_width_px / w;
  }
  return size;
}

void RasterCanvas::draw_text(cv::Point2d anchor, const std::string& s, double size, Rgb c, Align a, bool vertical,
                             bool bold) {
  int ascent = 0;
  cv::Mat mask = font_->render(s, size, bold, ascent);
  const double w = font_->text_width(s, size, bold);
  const double shift = a == Align::left ? 0 : a == Align::center ? w / 2 : w;
  int x0 = 0, y0 = 0;
  if (vertical) {
    cv::rotate(mask, mask, cv::ROTATE_90_COUNTERCLOCKWISE);
    x0 = static_cast<int>(std::lround(anchor.x)) - ascent;
    y0 = static_cast<int>(std::lround(anchor.y + shift)) - mask.rows;
  } else {
    x0 = static_cast<int>(std::lround(anchor.x - shift));
    y0 = static_cast<int>(std::lround(anchor.y)) - ascent;
  }
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      const int px = x0 + x, py = y0 + y;
      if (px < 0 || py < 0 || px >= img_.cols || py >= img_.rows) continue;
      const double k = mask.at<uint8_t>(y, x) / 255.0;
      if (k <= 0) continue;
      cv::Vec3b& dst = img_.at<cv::Vec3b>(py, px);
      dst[0] = static_cast<uint8_t>(dst[0] * (1 - k) + c.b * k);
      dst[1] = static_cast<uint8_t>(dst[1] * (1 - k) + c.g * k);
      dst[2] = static_cast<uint8_t>(dst[2] * (1 - k) + c.r * k);
    }
  }
}

void RasterCanvas::image(const cv::Rect2d& r, const cv::Mat& bgr) {
  cv::Mat scaled;
  const cv::Rect dst(static_cast<int>(std::lround(r.x)), static_cast<int>(std::lround(r.y)),
                     static_cast<int>(std::lround(r.width)), static_cast<int>(std::lround(r.height)));
  cv::resize(bgr, scaled, dst.size(), 0, 0, cv::INTER_AREA);
  const cv::Rect clip = dst & cv::Rect(0, 0, img_.cols, img_.rows);
  scaled(cv::Rect(clip.x - dst.x, clip.y - dst.y, clip.width, clip.height)).copyTo(img_(clip));
}

SvgCanvas::SvgCanvas(int w, int h, std::shared_ptr<Font> font, Rgb bg) : Canvas(std::move(font)), w_(w), h_(h) {
  body_ += "<rect x=\"0\" y=\"0\" width=\"" + std::to_string(w) + "\" height=\"" + std::to_string(h) + "\" fill=\"" +
           hex(bg) + "\"/>\n";
}

void SvgCanvas::draw_polyline(const std::vector<cv::Point2d>& pts, Rgb c, double width, bool dashed) {
  if (pts.size() < 2) return;
  std::string d;
  for (std::size_t i = 0; i < pts.size(); ++i) d += (i ? " L" : "M") + num(pts[i].x) + " " + num(pts[i].y);
  body_ += "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + hex(c) + "\" stroke-width=\"" + num(width) +
           "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"" +
           (dashed ? " stroke-dasharray=\"" + num(6 * width) + " " + num(4 * width) + "\"" : std::string()) + "/>\n";
}

void SvgCanvas::draw_fill_polygon(const std::vector<cv::Point2d>& pts, Rgb c, double alpha) {
  if (pts.size() < 3) return;
  std::string d;
  for (std::size_t i = 0; i < pts.size(); ++i) d += (i ? " L" : "M") + num(pts[i].x) + " " + num(pts[i].y);
  body_ += "<path d=\"" + d + " Z\" fill=\"" + hex(c) + "\"" +
           (alpha < 1 ? " fill-opacity=\"" + num(alpha) + "\"" : std::string()) + "/>\n";
}

void SvgCanvas::draw_text(cv::Point2d p, const std::string& s, double size, Rgb c, Align a, bool vertical, bool bold) {
  const char* anchor = a == Align::left ? "start" : a == Align::center ? "middle" : "end";
  body_ += "<text x=\"" + num(p.x) + "\" y=\"" + num(p.y) + "\" font-family=\"DejaVu Sans\" font-size=\"" + num(size) +
           "\" fill=\"" + hex(c) + "\" text-anchor=\"" + anchor + "\"" + (bold ? " font-weight=\"bold\"" : "") +
           (vertical ? " transform=\"rotate(-90 " + num(p.x) + " " + num(p.y) + ")\"" : std::string()) + ">" +
           markup_escape(s) + "</text>\n";
}

void SvgCanvas::image(const cv::Rect2d& r, const cv::Mat& bgr) {
  std::vector<uchar> png;
  cv::imencode(".png", bgr, png);
  const std::string enc = base64_encode({reinterpret_cast<const char*>(png.data()), png.size()});
  body_ += "<image x=\"" + num(r.x) + "\" y=\"" + num(r.y) + "\" width=\"" + num(r.width) + "\" height=\"" +
           num(r.height) + "\" href=\"data:image/png;base64," + enc + "\"/>\n";
}

std::string SvgCanvas::str() const {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         std::to_string(w_) + "\" height=\"" + std::to_string(h_) + "\" viewBox=\"0 0 " + std::to_string(w_) + " " +
         std::to_string(h_) + "\">\n" + body_ + "</svg>\n";
}

}  // namespace magnav::render
