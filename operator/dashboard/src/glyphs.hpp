#pragma once
// Internal to the renderer: text without allocation. Each printable ASCII
// glyph of every font size the panels use is rasterised once (by OpenCV's
// Hershey putText, into an alpha mask) when the first renderer is built; a
// frame only blends those masks. Design note: docs/DASHBOARD.md.
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace rover::dashboard::render_detail {

/// A font size of the dashboard: Hershey simplex at this scale and stroke.
struct FontSpec {
  double scale;
  int thickness;
};

/// Every size the panels draw with; text in any other size is drawn with
/// the nearest of these (test: GlyphCache.EverySizeUsedIsCached).
inline constexpr std::array<FontSpec, 11> kFontSpecs{{{1.0, 2},
                                                      {0.8, 2},
                                                      {0.7, 2},
                                                      {0.55, 1},
                                                      {0.5, 1},
                                                      {0.45, 1},
                                                      {0.42, 1},
                                                      {0.4, 1},
                                                      {0.38, 1},
                                                      {0.36, 1},
                                                      {0.35, 1}}};

class GlyphCache {
 public:
  static constexpr int kFirst = 32;  ///< ' '
  static constexpr int kLast = 126;  ///< '~'
  static constexpr int kCount = kLast - kFirst + 1;
  /// Sub-pixel pen positions each glyph is rasterised at (quarter pixels
  /// where the font size's advances allow it).
  static constexpr int kPhases = 4;

  /// The process-wide cache (built on first use, immutable afterwards).
  static const GlyphCache& Instance();

  /// Draws text with its baseline's left end at org (cv::putText's origin),
  /// clipped to img (CV_8UC3).
  void Draw(cv::Mat& img, std::string_view text, cv::Point org, double scale, int thickness,
            const cv::Scalar& color) const;
  /// Width in pixels as cv::getTextSize reports it.
  [[nodiscard]] int Width(std::string_view text, double scale, int thickness) const;
  /// Whether (scale, thickness) is one of kFontSpecs.
  [[nodiscard]] static bool Cached(double scale, int thickness);

 private:
  GlyphCache();
  struct Glyph {
    int dx = 0;  ///< mask's left column from the pen position
    int dy = 0;  ///< mask's top row from the baseline
    int width = 0;
    int height = 0;
    std::size_t offset = 0;  ///< into pool_
  };
  struct Face {
    FontSpec spec;
    std::array<double, kCount> advance{};  ///< pen advance [px]
    /// Fraction of a pixel the pen stood at when phase j was rasterised.
    std::array<double, kPhases> phase{};
    std::array<std::array<Glyph, kPhases>, kCount> glyph{};
  };
  [[nodiscard]] const Face& Find(double scale, int thickness) const;

  std::vector<Face> faces_;
  std::vector<uint8_t> pool_;  ///< every mask, row-major, one byte of coverage per pixel
};

}  // namespace rover::dashboard::render_detail
