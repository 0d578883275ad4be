// One drawing surface, two back-ends: RasterCanvas draws anti-aliased into a cv::Mat
// (PNG figures, video frames) with real glyphs from FreeType; SvgCanvas writes vector SVG
// for LaTeX (the paper uses the svg package). Coordinates are pixels, y down. Both use the
// same font metrics, so a layout is identical in PNG and SVG.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace magnav::render {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

enum class Align { left, center, right };

// Glyph metrics and bitmaps of DejaVu Sans (regular and bold).
class Font {
 public:
  // Throws std::runtime_error naming the font file when it cannot be loaded.
  static std::shared_ptr<Font> load_default();
  ~Font();
  double text_width(const std::string& s, double size_px, bool bold = false) const;
  // Renders `s` into an 8-bit coverage image (baseline at `ascent` from the top).
  cv::Mat render(const std::string& s, double size_px, bool bold, int& ascent) const;

 private:
  Font() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual int width() const = 0;
  virtual int height() const = 0;
  // A mark (a line or a shape) that would leave the canvas is drawn (cut) and noted as a
  // layout issue, as text is.
  void polyline(const std::vector<cv::Point2d>& pts, Rgb c, double width_px, bool dashed = false);
  void fill_polygon(const std::vector<cv::Point2d>& pts, Rgb c, double alpha = 1.0);
  // `anchor` is on the baseline; vertical text reads bottom to top (y-axis labels). Text
  // that would leave the canvas is drawn (cut) and noted as a layout issue.
  void text(cv::Point2d anchor, const std::string& s, double size_px, Rgb c, Align a, bool vertical = false,
            bool bold = false);
  virtual void image(const cv::Rect2d& where, const cv::Mat& bgr) = 0;
  double text_width(const std::string& s, double size_px, bool bold = false) const {
    return font_->text_width(s, size_px, bold);
  }
  // The anchor moved just enough that the text lies inside the canvas (where it fits): a
  // label near an edge stays whole.
  cv::Point2d anchor_inside(cv::Point2d anchor, const std::string& s, double size_px, Align a, bool vertical = false,
                            bool bold = false) const;
  // The size at which `s` is at most `max_width_px` wide (size_px when it already is).
  double size_to_fit(const std::string& s, double size_px, double max_width_px, bool bold = false) const;
  void rect(const cv::Rect2d& r, Rgb c, double alpha = 1.0);
  void rect_outline(const cv::Rect2d& r, Rgb c, double width_px);
  // What a drawing could not lay out cleanly (a label with no place clear of the data),
  // one line each, for the job to report and the tests to refuse.
  void note_layout_issue(std::string what) { layout_issues_.push_back(std::move(what)); }
  const std::vector<std::string>& layout_issues() const { return layout_issues_; }
  // Every pair of texts drawn so far whose boxes (width by the font's ascent and descent)
  // overlap by more than a pixel, one line each: a label over another, whoever placed them.
  std::vector<std::string> overlapping_texts() const;

 protected:
  explicit Canvas(std::shared_ptr<Font> font) : font_(std::move(font)) {}
  virtual void draw_text(cv::Point2d anchor, const std::string& s, double size_px, Rgb c, Align a, bool vertical,
                         bool bold) = 0;
  virtual void draw_polyline(const std::vector<cv::Point2d>& pts, Rgb c, double width_px, bool dashed) = 0;
  virtual void draw_fill_polygon(const std::vector<cv::Point2d>& pts, Rgb c, double alpha) = 0;
  std::shared_ptr<Font> font_;

 private:
  std::vector<std::string> layout_issues_;
  struct DrawnText {
    double x0, x1, y0, y1;
    std::string text;
  };
  std::vector<DrawnText> drawn_texts_;
};

class RasterCanvas : public Canvas {
 public:
  RasterCanvas(int w, int h, std::shared_ptr<Font> font, Rgb background = {255, 255, 255});
  // Draws over an existing BGR image (video frames).
  RasterCanvas(cv::Mat image, std::shared_ptr<Font> font) : Canvas(std::move(font)), img_(std::move(image)) {}
  int width() const override { return img_.cols; }
  int height() const override { return img_.rows; }
  void draw_polyline(const std::vector<cv::Point2d>& pts, Rgb c, double width_px, bool dashed) override;
  void draw_fill_polygon(const std::vector<cv::Point2d>& pts, Rgb c, double alpha) override;
  void draw_text(cv::Point2d anchor, const std::string& s, double size_px, Rgb c, Align a, bool vertical,
                 bool bold) override;
  void image(const cv::Rect2d& where, const cv::Mat& bgr) override;
  const cv::Mat& mat() const { return img_; }

 private:
  cv::Mat img_;
};

class SvgCanvas : public Canvas {
 public:
  SvgCanvas(int w, int h, std::shared_ptr<Font> font, Rgb background = {255, 255, 255});
  int width() const override { return w_; }
  int height() const override { return h_; }
  void draw_polyline(const std::vector<cv::Point2d>& pts, Rgb c, double width_px, bool dashed) override;
  void draw_fill_polygon(const std::vector<cv::Point2d>& pts, Rgb c, double alpha) override;
  void draw_text(cv::Point2d anchor, const std::string& s, double size_px, Rgb c, Align a, bool vertical,
                 bool bold) override;
  void image(const cv::Rect2d& where, const cv::Mat& bgr) override;
  std::string str() const;

 private:
  int w_, h_;
  std::string body_;
};

}  // namespace magnav::render
