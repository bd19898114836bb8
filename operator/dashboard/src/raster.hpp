#pragma once
// Internal to the renderer: the shapes the panels draw, rasterised straight
// into a CV_8UC3 image (or an ROI of one) without allocating. Every buffer is
// sized when the renderer is constructed (RasterScratch); a frame only writes
// into them. Design note: docs/DASHBOARD.md.
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "rover/dashboard/renderer.hpp"  // RasterScratch

namespace rover::dashboard::render_detail {

/// BGR color of a cv::Scalar (the renderer's color constants).
struct Bgr {
  uint8_t b;
  uint8_t g;
  uint8_t r;
};
[[nodiscard]] Bgr ToBgr(const cv::Scalar& c);

/// Blends `color` into pixel p with coverage a in [0, 1].
inline void Blend(uint8_t* p, Bgr color, float a) {
  if (a >= 1.0f) {
    p[0] = color.b;
    p[1] = color.g;
    p[2] = color.r;
    return;
  }
  p[0] = static_cast<uint8_t>(static_cast<float>(p[0]) + (static_cast<float>(color.b) - p[0]) * a + 0.5f);
  p[1] = static_cast<uint8_t>(static_cast<float>(p[1]) + (static_cast<float>(color.g) - p[1]) * a + 0.5f);
  p[2] = static_cast<uint8_t>(static_cast<float>(p[2]) + (static_cast<float>(color.r) - p[2]) * a + 0.5f);
}

/// The drawing calls of one frame on one target image. Coordinates are
/// pixels of `img` with pixel (x, y) centred at (x, y), as in OpenCV; shapes
/// are clipped to the image. Strokes are anti-aliased unless `aa` is false
/// (then a pixel is either covered or not, like OpenCV's LINE_8).
class Raster {
 public:
  Raster(cv::Mat& img, RasterScratch& scratch) : img_(img), s_(scratch) {}

  /// Filled axis-aligned rectangle, corners inclusive (cv::rectangle FILLED).
  void FillRect(cv::Point p1, cv::Point p2, const cv::Scalar& color);
  void FillRect(const cv::Rect& r, const cv::Scalar& color);
  /// One-pixel outline of r (cv::rectangle(img, r, color, 1)).
  void StrokeRect(const cv::Rect& r, const cv::Scalar& color);
  /// One-pixel outline with inclusive corners (cv::rectangle(img, p1, p2, color, 1)).
  void StrokeRect(cv::Point p1, cv::Point p2, const cv::Scalar& color);
  /// The whole image in one color.
  void Clear(const cv::Scalar& color);

  /// Segment of the given width with round caps.
  void Line(cv::Point2d a, cv::Point2d b, double thickness, const cv::Scalar& color, bool aa = true);
  /// Connected segments, blended once (joints are not darker than the rest).
  void Polyline(const cv::Point* pts, int n, bool closed, double thickness, const cv::Scalar& color,
                bool aa = true);
  /// Shaft a -> tip plus two head strokes at +/- 45 deg, head length
  /// tip_fraction of the shaft (cv::arrowedLine's shape).
  void Arrow(cv::Point2d a, cv::Point2d tip, double thickness, const cv::Scalar& color, double tip_fraction);
  /// Filled disc of radius r.
  void Disc(cv::Point2d c, double r, const cv::Scalar& color, bool aa = true);
  /// Circle of radius r, stroke width thickness.
  void Ring(cv::Point2d c, double r, double thickness, const cv::Scalar& color);
  /// Ellipse outline centred at c with semi-axes a, b [px], the a-axis at
  /// angle_rad from +x toward -y (counter-clockwise on screen).
  void Ellipse(cv::Point2d c, double a, double b, double angle_rad, double thickness,
               const cv::Scalar& color);
  /// Filled polygon (even-odd rule), anti-aliased edges: coverage from four
  /// sub-rows per pixel row and exact horizontal overlap.
  void FillPolygon(const cv::Point* pts, int n, const cv::Scalar& color);
  void FillPolygon(const cv::Point2d* pts, int n, const cv::Scalar& color);

 private:
  struct Box {
    int x0;
    int y0;
    int x1;  ///< inclusive
    int y1;  ///< inclusive
    [[nodiscard]] bool empty() const { return x1 < x0 || y1 < y0; }
  };
  /// The box around [lo, hi] grown by margin, clipped to the image.
  [[nodiscard]] Box Clip(double x_lo, double y_lo, double x_hi, double y_hi, double margin) const;
  void ClearCoverage(const Box& b);
  /// Max-combines a round-capped segment of radius r into the coverage.
  void AddCapsule(cv::Point2d a, cv::Point2d b, double r, bool aa);
  /// Blends color by the coverage inside b and zeroes it again.
  void Composite(const Box& b, const cv::Scalar& color);
  template <typename P>
  void FillPolygonImpl(const P* pts, int n, const cv::Scalar& color);

  cv::Mat& img_;
  RasterScratch& s_;
};

}  // namespace rover::dashboard::render_detail
