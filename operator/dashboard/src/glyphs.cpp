// The glyph cache: one alpha mask per printable ASCII character and font
// size, rasterised by OpenCV once; drawing a string blends the masks at the
// pen positions Hershey's advances give (rounded to whole pixels).
#include "glyphs.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "raster.hpp"

namespace rover::dashboard::render_detail {
namespace {
constexpr int kFontFace = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kSameScale = 1e-6;
}  // namespace

const GlyphCache& GlyphCache::Instance() {
  static const GlyphCache cache;
  return cache;
}

bool GlyphCache::Cached(double scale, int thickness) {
  return std::any_of(kFontSpecs.begin(), kFontSpecs.end(), [&](const FontSpec& f) {
    return std::abs(f.scale - scale) < kSameScale && f.thickness == thickness;
  });
}

GlyphCache::GlyphCache() {
  faces_.reserve(kFontSpecs.size());
  int base = 0;
  // At scale 1 and thickness 0 getTextSize gives an advance in font units.
  const int space_units = cv::getTextSize(" ", kFontFace, 1.0, 0, &base).width;
  constexpr int kMaxSpaces = 24;
  for (const FontSpec& spec : kFontSpecs) {
    Face face;
    face.spec = spec;
    // putText only takes whole-pixel origins, but spaces have no ink: k
    // spaces before the glyph put its pen at a fraction frac(k * space
    // advance); for each wanted phase take the k that comes closest.
    const double space_px = space_units * spec.scale;
    std::array<int, kPhases> spaces{};
    for (int j = 0; j < kPhases; ++j) {
      const double want = static_cast<double>(j) / kPhases;
      double best = 2.0;
      for (int k = 0; k <= kMaxSpaces; ++k) {
        const double f = k * space_px - std::floor(k * space_px);
        const double d = std::min(std::abs(f - want), 1.0 - std::abs(f - want));
        if (d < best - 1e-9) {
          best = d;
          spaces[static_cast<std::size_t>(j)] = k;
          face.phase[static_cast<std::size_t>(j)] = f;
        }
      }
    }
    // A canvas generous for any glyph of this size: Hershey simplex spans
    // about 32 units above and 10 below the baseline, at most 30 wide.
    const int pad = 2 * spec.thickness + 6;
    const int glyph_w = static_cast<int>(std::ceil(40.0 * spec.scale)) + 2 * pad;
    const int h = static_cast<int>(std::ceil(56.0 * spec.scale)) + 2 * pad;
    const cv::Point org(pad, pad + static_cast<int>(std::ceil(40.0 * spec.scale)));
    const int w = glyph_w + static_cast<int>(std::ceil(kMaxSpaces * space_px)) + 2;
    cv::Mat canvas(h, w, CV_8UC1);
    for (int c = kFirst; c <= kLast; ++c) {
      const auto k = static_cast<std::size_t>(c - kFirst);
      face.advance[k] =
          cv::getTextSize(std::string(1, static_cast<char>(c)), kFontFace, 1.0, 0, &base).width * spec.scale;
      for (int j = 0; j < kPhases; ++j) {
        const int n_spaces = spaces[static_cast<std::size_t>(j)];
        const int pen_x = org.x + static_cast<int>(std::floor(n_spaces * space_px));
        const cv::Rect window(pen_x - pad, 0, glyph_w, h);
        cv::Mat mask = canvas(window);
        mask.setTo(0);
        cv::putText(canvas, std::string(static_cast<std::size_t>(n_spaces), ' ') + static_cast<char>(c), org,
                    kFontFace, spec.scale, cv::Scalar(255), spec.thickness, cv::LINE_AA);
        const cv::Rect box = cv::boundingRect(mask);
        Glyph& g = face.glyph[k][static_cast<std::size_t>(j)];
        if (box.area() == 0) continue;  // space
        g.dx = box.x + window.x - pen_x;
        g.dy = box.y - org.y;
        g.width = box.width;
        g.height = box.height;
        g.offset = pool_.size();
        for (int y = 0; y < box.height; ++y) {
          const uint8_t* row = mask.ptr<uint8_t>(box.y + y) + box.x;
          pool_.insert(pool_.end(), row, row + box.width);
        }
      }
    }
    faces_.push_back(face);
  }
}

const GlyphCache::Face& GlyphCache::Find(double scale, int thickness) const {
  const Face* best = &faces_.front();
  double best_d = 1e9;
  for (const Face& f : faces_) {
    const double d = std::abs(f.spec.scale - scale) + (f.spec.thickness == thickness ? 0.0 : 10.0);
    if (d < best_d) {
      best_d = d;
      best = &f;
    }
  }
  return *best;
}

int GlyphCache::Width(std::string_view text, double scale, int thickness) const {
  const Face& f = Find(scale, thickness);
  double w = 0.0;
  for (char ch : text) {
    const int c = static_cast<unsigned char>(ch);
    w += f.advance[static_cast<std::size_t>((c >= kFirst && c <= kLast ? c : '?') - kFirst)];
  }
  return static_cast<int>(std::lrint(w + thickness));  // rounds like cvRound (half to even)
}

void GlyphCache::Draw(cv::Mat& img, std::string_view text, cv::Point org, double scale, int thickness,
                      const cv::Scalar& color) const {
  const Face& f = Find(scale, thickness);
  const Bgr col = ToBgr(color);
  double pen = org.x;
  for (char ch : text) {
    int c = static_cast<unsigned char>(ch);
    if (c < kFirst || c > kLast) c = '?';
    const auto k = static_cast<std::size_t>(c - kFirst);
    // The rasterised phase nearest to the pen's position.
    const double whole = std::floor(pen);
    std::size_t best = 0;
    double best_d = 2.0;
    double best_base = whole;
    for (std::size_t j = 0; j < kPhases; ++j) {
      for (double base : {whole - 1.0, whole, whole + 1.0}) {
        const double d = std::abs(pen - (base + f.phase[j]));
        if (d < best_d) {
          best_d = d;
          best = j;
          best_base = base;
        }
      }
    }
    const Glyph& g = f.glyph[k][best];
    const int x0 = static_cast<int>(best_base) + g.dx;
    const int y0 = org.y + g.dy;
    pen += f.advance[k];
    if (g.width == 0) continue;
    const int cx0 = std::max(0, -x0);
    const int cy0 = std::max(0, -y0);
    const int cx1 = std::min(g.width, img.cols - x0);
    const int cy1 = std::min(g.height, img.rows - y0);
    for (int y = cy0; y < cy1; ++y) {
      const uint8_t* m = pool_.data() + g.offset + static_cast<std::size_t>(y) * g.width;
      uint8_t* p = img.ptr<uint8_t>(y0 + y) + 3 * (x0 + cx0);
      for (int x = cx0; x < cx1; ++x, p += 3) {
        const int a = m[x];
        if (a == 0) continue;
        // p + (color - p) * a / 255, in integers, rounded.
        p[0] = static_cast<uint8_t>((p[0] * (255 - a) + col.b * a + 127) / 255);
        p[1] = static_cast<uint8_t>((p[1] * (255 - a) + col.g * a + 127) / 255);
        p[2] = static_cast<uint8_t>((p[2] * (255 - a) + col.r * a + 127) / 255);
      }
    }
  }
}

}  // namespace rover::dashboard::render_detail
