// The renderer's own rasteriser: strokes are max-combined signed-distance
// coverage of round-capped segments (so a polyline's joints blend once),
// filled polygons are scanline coverage. No allocation after RasterScratch.
#include "raster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "rover/common/units.hpp"

namespace rover::dashboard::render_detail {
namespace {

constexpr int kSubRows = 4;             ///< sub-scanlines per pixel row of a filled polygon
constexpr int kMaxCrossings = 256;      ///< edge crossings kept per sub-scanline (more are dropped)
constexpr int kMaxOutlinePoints = 720;  ///< ellipse outline resolution cap
constexpr double kFar = 1e6;            ///< coordinates beyond this are clamped (absurd inputs)

/// Half width of an anti-aliased stroke: strokes of 2 px and more get half a
/// pixel more on each side, which is how wide OpenCV's LINE_AA strokes look
/// (its polygon edges are drawn as one more anti-aliased pixel).
double StrokeRadius(double thickness, bool aa) {
  const double t = std::max(thickness, 1.0);
  return aa && t >= 2.0 ? 0.5 * t + 0.5 : 0.5 * t;
}

double Finite(double v) { return std::isfinite(v) ? std::clamp(v, -kFar, kFar) : -kFar; }
cv::Point2d Finite(cv::Point2d p) { return {Finite(p.x), Finite(p.y)}; }

}  // namespace

RasterScratch::RasterScratch(int w, int h)
    : max_width(w),
      max_height(h),
      coverage(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0f),
      row_coverage(static_cast<std::size_t>(w) + 2, 0.0f),
      row_interior(static_cast<std::size_t>(w) + 2, 0.0f),
      outline(kMaxOutlinePoints + 1) {}

Bgr ToBgr(const cv::Scalar& c) {
  auto u = [](double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); };
  return {u(c[0]), u(c[1]), u(c[2])};
}

Raster::Box Raster::Clip(double x_lo, double y_lo, double x_hi, double y_hi, double margin) const {
  const int w = std::min(img_.cols, s_.max_width);
  const int h = std::min(img_.rows, s_.max_height);
  Box b{};
  b.x0 = static_cast<int>(std::max(0.0, std::floor(Finite(x_lo) - margin)));
  b.y0 = static_cast<int>(std::max(0.0, std::floor(Finite(y_lo) - margin)));
  b.x1 = static_cast<int>(std::min(static_cast<double>(w - 1), std::ceil(Finite(x_hi) + margin)));
  b.y1 = static_cast<int>(std::min(static_cast<double>(h - 1), std::ceil(Finite(y_hi) + margin)));
  return b;
}

void Raster::FillRect(cv::Point p1, cv::Point p2, const cv::Scalar& color) {
  const int w = img_.cols;
  const int h = img_.rows;
  const int x0 = std::max(0, std::min(p1.x, p2.x));
  const int x1 = std::min(w - 1, std::max(p1.x, p2.x));
  const int y0 = std::max(0, std::min(p1.y, p2.y));
  const int y1 = std::min(h - 1, std::max(p1.y, p2.y));
  if (x1 < x0 || y1 < y0) return;
  const Bgr c = ToBgr(color);
  uint8_t* first = img_.ptr<uint8_t>(y0) + 3 * x0;
  uint8_t* p = first;
  for (int x = x0; x <= x1; ++x, p += 3) {
    p[0] = c.b;
    p[1] = c.g;
    p[2] = c.r;
  }
  const std::size_t bytes = 3 * static_cast<std::size_t>(x1 - x0 + 1);
  for (int y = y0 + 1; y <= y1; ++y) std::memcpy(img_.ptr<uint8_t>(y) + 3 * x0, first, bytes);
}

void Raster::FillRect(const cv::Rect& r, const cv::Scalar& color) {
  if (r.width <= 0 || r.height <= 0) return;
  FillRect(r.tl(), {r.x + r.width - 1, r.y + r.height - 1}, color);
}

void Raster::StrokeRect(cv::Point p1, cv::Point p2, const cv::Scalar& color) {
  const cv::Point lo(std::min(p1.x, p2.x), std::min(p1.y, p2.y));
  const cv::Point hi(std::max(p1.x, p2.x), std::max(p1.y, p2.y));
  FillRect(lo, {hi.x, lo.y}, color);
  FillRect({lo.x, hi.y}, hi, color);
  FillRect(lo, {lo.x, hi.y}, color);
  FillRect({hi.x, lo.y}, hi, color);
}

void Raster::StrokeRect(const cv::Rect& r, const cv::Scalar& color) {
  if (r.width <= 0 || r.height <= 0) return;
  StrokeRect(r.tl(), {r.x + r.width - 1, r.y + r.height - 1}, color);
}

void Raster::Clear(const cv::Scalar& color) {
  if (img_.rows <= 0 || img_.cols <= 0) return;
  FillRect({0, 0}, {img_.cols - 1, 0}, color);
  const std::size_t bytes = static_cast<std::size_t>(img_.cols) * 3;
  for (int y = 1; y < img_.rows; ++y) std::memcpy(img_.ptr<uint8_t>(y), img_.ptr<uint8_t>(0), bytes);
}

void Raster::ClearCoverage(const Box& b) {
  for (int y = b.y0; y <= b.y1; ++y) {
    float* c = s_.coverage.data() + static_cast<std::size_t>(y) * s_.max_width;
    std::fill(c + b.x0, c + b.x1 + 1, 0.0f);
  }
}

void Raster::AddCapsule(cv::Point2d a, cv::Point2d b, double r, bool aa) {
  a = Finite(a);
  b = Finite(b);
  const Box box =
      Clip(std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y), r + 1.0);
  if (box.empty()) return;
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  const double inv_len2 = len2 > 1e-12 ? 1.0 / len2 : 0.0;
  // A long diagonal segment has a large box but a thin band: per row, only
  // the x range within r + 1 of the segment's line is visited.
  const double len = std::sqrt(len2);
  const double reach = aa ? r + 0.5 : r + 1e-9;  // coverage is 0 from here on
  const double reach2 = reach * reach;
  for (int y = box.y0; y <= box.y1; ++y) {
    int x_lo = box.x0;
    int x_hi = box.x1;
    if (std::abs(dy) > 1e-9 && len > 0.0) {
      // |cross((p - a), d)| / len <= r + 1  <=>  x within a band around the line at row y.
      const double x_mid = a.x + (y - a.y) * dx / dy;
      const double half = (r + 1.5) * len / std::abs(dy);
      x_lo = std::max(x_lo, static_cast<int>(std::floor(x_mid - half)));
      x_hi = std::min(x_hi, static_cast<int>(std::ceil(x_mid + half)));
    }
    float* row = s_.coverage.data() + static_cast<std::size_t>(y) * s_.max_width;
    for (int x = x_lo; x <= x_hi; ++x) {
      const double px = x - a.x;
      const double py = y - a.y;
      const double t = std::clamp((px * dx + py * dy) * inv_len2, 0.0, 1.0);
      const double ex = px - t * dx;
      const double ey = py - t * dy;
      const double d2 = ex * ex + ey * ey;
      if (d2 >= reach2 || row[x] >= 1.0f) continue;  // outside the stroke, or already full
      float c = 0.0f;
      if (aa) {
        c = static_cast<float>(std::clamp(r + 0.5 - std::sqrt(d2), 0.0, 1.0));
      } else {
        c = 1.0f;
      }
      row[x] = std::max(row[x], c);
    }
  }
}

void Raster::Composite(const Box& b, const cv::Scalar& color) {
  const Bgr c = ToBgr(color);
  for (int y = b.y0; y <= b.y1; ++y) {
    float* cov = s_.coverage.data() + static_cast<std::size_t>(y) * s_.max_width;
    uint8_t* p = img_.ptr<uint8_t>(y);
    for (int x = b.x0; x <= b.x1; ++x) {
      const float a = cov[x];
      if (a > 0.0f) {
        Blend(p + 3 * x, c, a);
        cov[x] = 0.0f;
      }
    }
  }
}

void Raster::Line(cv::Point2d a, cv::Point2d b, double thickness, const cv::Scalar& color, bool aa) {
  const double r = StrokeRadius(thickness, aa);
  a = Finite(a);
  b = Finite(b);
  const Box box =
      Clip(std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y), r + 1.0);
  if (box.empty()) return;
  AddCapsule(a, b, r, aa);
  Composite(box, color);
}

void Raster::Polyline(const cv::Point* pts, int n, bool closed, double thickness, const cv::Scalar& color,
                      bool aa) {
  if (n <= 0) return;
  const double r = StrokeRadius(thickness, aa);
  double x_lo = pts[0].x;
  double x_hi = pts[0].x;
  double y_lo = pts[0].y;
  double y_hi = pts[0].y;
  for (int i = 1; i < n; ++i) {
    x_lo = std::min(x_lo, static_cast<double>(pts[i].x));
    x_hi = std::max(x_hi, static_cast<double>(pts[i].x));
    y_lo = std::min(y_lo, static_cast<double>(pts[i].y));
    y_hi = std::max(y_hi, static_cast<double>(pts[i].y));
  }
  const Box box = Clip(x_lo, y_lo, x_hi, y_hi, r + 1.0);
  if (box.empty()) return;
  if (n == 1) AddCapsule(pts[0], pts[0], r, aa);
  for (int i = 0; i + 1 < n; ++i) {
    // A repeated point adds nothing (the timeline has several samples per pixel).
    if (i > 0 && pts[i + 1] == pts[i]) continue;
    AddCapsule(pts[i], pts[i + 1], r, aa);
  }
  if (closed && n > 2) AddCapsule(pts[n - 1], pts[0], r, aa);
  Composite(box, color);
}

void Raster::Arrow(cv::Point2d a, cv::Point2d tip, double thickness, const cv::Scalar& color,
                   double tip_fraction) {
  a = Finite(a);
  tip = Finite(tip);
  const double r = StrokeRadius(thickness, true);
  const double head = std::hypot(tip.x - a.x, tip.y - a.y) * tip_fraction;
  const double back = std::atan2(a.y - tip.y, a.x - tip.x);
  const cv::Point2d h1(std::round(tip.x + head * std::cos(back + kPi / 4)),
                       std::round(tip.y + head * std::sin(back + kPi / 4)));
  const cv::Point2d h2(std::round(tip.x + head * std::cos(back - kPi / 4)),
                       std::round(tip.y + head * std::sin(back - kPi / 4)));
  const Box box = Clip(std::min({a.x, tip.x, h1.x, h2.x}), std::min({a.y, tip.y, h1.y, h2.y}),
                       std::max({a.x, tip.x, h1.x, h2.x}), std::max({a.y, tip.y, h1.y, h2.y}), r + 1.0);
  if (box.empty()) return;
  AddCapsule(a, tip, r, true);
  AddCapsule(h1, tip, r, true);
  AddCapsule(h2, tip, r, true);
  Composite(box, color);
}

void Raster::Disc(cv::Point2d c, double r, const cv::Scalar& color, bool aa) {
  c = Finite(c);
  r = std::clamp(r, 0.0, kFar);
  const Box box = Clip(c.x, c.y, c.x, c.y, r + 1.0);
  if (box.empty()) return;
  const Bgr col = ToBgr(color);
  // Per row: the run inside r - 0.5 is fully covered (a plain fill); only the
  // pixels between that and r + 0.5 need their distance.
  const double outer = aa ? r + 0.5 : r;
  const double inner = aa ? r - 0.5 : r;
  for (int y = box.y0; y <= box.y1; ++y) {
    const double dy = y - c.y;
    if (std::abs(dy) >= outer + 1e-9) continue;
    const double half_out = std::sqrt(std::max(outer * outer - dy * dy, 0.0));
    const double half_in = inner > std::abs(dy) ? std::sqrt(inner * inner - dy * dy) : -1.0;
    const int xa = std::max(box.x0, static_cast<int>(std::floor(c.x - half_out)));
    const int xb = std::min(box.x1, static_cast<int>(std::ceil(c.x + half_out)));
    const int fa = half_in >= 0.0 ? static_cast<int>(std::ceil(c.x - half_in)) : xb + 1;
    const int fb = half_in >= 0.0 ? static_cast<int>(std::floor(c.x + half_in)) : xb;
    uint8_t* p = img_.ptr<uint8_t>(y);
    for (int x = xa; x <= xb; ++x) {
      if (x >= fa && x <= fb) {
        Blend(p + 3 * x, col, 1.0f);
        continue;
      }
      const double dx = x - c.x;
      const double d = std::sqrt(dx * dx + dy * dy);
      const float a =
          aa ? static_cast<float>(std::clamp(r + 0.5 - d, 0.0, 1.0)) : (d <= r + 1e-9 ? 1.0f : 0.0f);
      if (a > 0.0f) Blend(p + 3 * x, col, a);
    }
  }
}

void Raster::Ring(cv::Point2d c, double r, double thickness, const cv::Scalar& color) {
  c = Finite(c);
  r = std::clamp(r, 0.0, kFar);
  const double half = 0.5 * StrokeRadius(thickness, true) + 0.25 * std::max(thickness, 1.0);
  const double outer = r + half + 0.5;
  const double inner = r - half - 0.5;  // nothing inside this
  const Box box = Clip(c.x, c.y, c.x, c.y, outer + 0.5);
  if (box.empty()) return;
  const Bgr col = ToBgr(color);
  for (int y = box.y0; y <= box.y1; ++y) {
    const double dy = y - c.y;
    if (std::abs(dy) >= outer) continue;
    const double half_out = std::sqrt(outer * outer - dy * dy);
    const double half_in = inner > std::abs(dy) ? std::sqrt(inner * inner - dy * dy) : -1.0;
    const int xa = std::max(box.x0, static_cast<int>(std::floor(c.x - half_out)));
    const int xb = std::min(box.x1, static_cast<int>(std::ceil(c.x + half_out)));
    // The hole: pixels strictly inside `inner` have no coverage.
    const int ha = half_in >= 0.0 ? static_cast<int>(std::floor(c.x - half_in)) + 1 : xb + 1;
    const int hb = half_in >= 0.0 ? static_cast<int>(std::ceil(c.x + half_in)) - 1 : xb;
    uint8_t* p = img_.ptr<uint8_t>(y);
    for (int x = xa; x <= xb; ++x) {
      if (x >= ha && x <= hb) {
        x = hb;
        continue;
      }
      const double dx = x - c.x;
      const double d = std::abs(std::sqrt(dx * dx + dy * dy) - r);
      const float a = static_cast<float>(std::clamp(half + 0.5 - d, 0.0, 1.0));
      if (a > 0.0f) Blend(p + 3 * x, col, a);
    }
  }
}

void Raster::Ellipse(cv::Point2d c, double a, double b, double angle_rad, double thickness,
                     const cv::Scalar& color) {
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(angle_rad) || a < 0.0 || b < 0.0) return;
  c = Finite(c);
  a = std::min(a, kFar);
  b = std::min(b, kFar);
  // Points about every 2 px of the outline (Ramanujan's perimeter estimate).
  const double perimeter = kPi * (3.0 * (a + b) - std::sqrt((3.0 * a + b) * (a + 3.0 * b)));
  const int n = std::clamp(static_cast<int>(perimeter / 2.0), 16, kMaxOutlinePoints);
  const double ca = std::cos(angle_rad);
  const double sa = std::sin(angle_rad);
  cv::Point2d* pts = s_.outline.data();
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * kPi * k / n;
    const double u = a * std::cos(t);
    const double v = b * std::sin(t);
    pts[k] = {c.x + u * ca - v * sa, c.y - (u * sa + v * ca)};  // image y points down
  }
  const double r = StrokeRadius(thickness, true);
  const double extent = std::max(a, b);
  const Box box = Clip(c.x - extent, c.y - extent, c.x + extent, c.y + extent, r + 1.0);
  if (box.empty()) return;
  for (int k = 0; k < n; ++k) AddCapsule(pts[k], pts[(k + 1) % n], r, true);
  Composite(box, color);
}

template <typename P>
void Raster::FillPolygonImpl(const P* pts, int n, const cv::Scalar& color) {
  if (n < 3) return;
  double y_lo = kFar;
  double y_hi = -kFar;
  double x_lo = kFar;
  double x_hi = -kFar;
  for (int i = 0; i < n; ++i) {
    const double x = Finite(static_cast<double>(pts[i].x));
    const double y = Finite(static_cast<double>(pts[i].y));
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
  }
  const Box box = Clip(x_lo, y_lo, x_hi, y_hi, 1.0);
  if (box.empty()) return;
  const Bgr col = ToBgr(color);
  const double x_min = -0.5;
  const double x_max = std::min(img_.cols, s_.max_width) - 0.5;
  float* acc = s_.row_coverage.data();
  float* interior = s_.row_interior.data();
  std::array<double, kMaxCrossings> xs{};
  constexpr float kWeight = 1.0f / kSubRows;
  for (int y = box.y0; y <= box.y1; ++y) {
    std::fill(acc + box.x0, acc + box.x1 + 2, 0.0f);
    std::fill(interior + box.x0, interior + box.x1 + 2, 0.0f);
    bool any = false;
    for (int s = 0; s < kSubRows; ++s) {
      const double sy = y - 0.5 + (s + 0.5) / kSubRows;
      int m = 0;
      for (int i = 0; i < n && m < kMaxCrossings; ++i) {
        const P& p = pts[i];
        const P& q = pts[(i + 1) % n];
        const double py = Finite(static_cast<double>(p.y));
        const double qy = Finite(static_cast<double>(q.y));
        if ((py <= sy && sy < qy) || (qy <= sy && sy < py)) {
          const double px = Finite(static_cast<double>(p.x));
          const double qx = Finite(static_cast<double>(q.x));
          xs[static_cast<std::size_t>(m++)] = px + (sy - py) * (qx - px) / (qy - py);
        }
      }
      std::sort(xs.begin(), xs.begin() + m);
      for (int k = 0; k + 1 < m; k += 2) {
        const double xa = std::clamp(xs[static_cast<std::size_t>(k)], x_min, x_max);
        const double xb = std::clamp(xs[static_cast<std::size_t>(k) + 1], x_min, x_max);
        if (xb <= xa) continue;
        any = true;
        // Pixel i spans [i - 0.5, i + 0.5].
        const int ia = static_cast<int>(std::floor(xa + 0.5));
        const int ib = std::min(static_cast<int>(std::floor(xb + 0.5)), box.x1);
        if (ia >= ib) {
          acc[ia] += static_cast<float>(xb - xa) * kWeight;
          continue;
        }
        acc[ia] += static_cast<float>(ia + 0.5 - xa) * kWeight;
        acc[ib] += static_cast<float>(std::min(xb, ib + 0.5) - (ib - 0.5)) * kWeight;
        interior[ia + 1] += kWeight;
        interior[ib] -= kWeight;
      }
    }
    if (!any) continue;
    uint8_t* p = img_.ptr<uint8_t>(y);
    float run = 0.0f;
    for (int x = box.x0; x <= box.x1; ++x) {
      run += interior[x];
      const float a = std::min(acc[x] + run, 1.0f);
      if (a > 0.002f) Blend(p + 3 * x, col, a);
    }
  }
}

void Raster::FillPolygon(const cv::Point* pts, int n, const cv::Scalar& color) {
  FillPolygonImpl(pts, n, color);
}
void Raster::FillPolygon(const cv::Point2d* pts, int n, const cv::Scalar& color) {
  FillPolygonImpl(pts, n, color);
}

}  // namespace rover::dashboard::render_detail
