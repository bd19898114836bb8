#pragma once
// The headless traction dashboard: DashboardInput -> 1280x720 BGR image (fixed
// layout; resize the result if another size is needed)
// (OpenCV core/imgproc only, Hershey fonts, no display). Pure: the same input
// gives the same pixels.
#include <opencv2/core.hpp>

#include <array>
#include <string>
#include <vector>

#include "rover/dashboard/dashboard_input.hpp"

namespace rover::dashboard {

struct DashboardOptions {
  double side_view_px_per_m = 230.0;  ///< side view scale [px/m]
  double timeline_window_s = 20.0;    ///< sigma timeline span [s]
  /// Unit printed next to sigma: sqrt(det(Gf Gf^T)) with G in 1/m (wheel torque
  /// to body force) is 1/m^2; set it if the vehicle scales sigma differently.
  std::string sigma_unit = "1/m^2";
};

/// A 2-D ellipse in a plane [units of its semi-axes].
struct Ellipse2d {
  double major = kNoData;      ///< semi-axis
  double minor = kNoData;      ///< semi-axis
  double angle_rad = kNoData;  ///< elevation of the major axis from the first plane axis
};

/// Orthogonal projection (shadow) of the 3-D ellipsoid {A u : |u| <= 1},
/// A = [axis_0 s_0, axis_1 s_1, axis_2 s_2], onto the x-z plane of its frame:
/// the ellipse with shape matrix P A A^T P^T, P selecting rows x and z. Used for
/// the moment ellipsoid (mx horizontal, mz vertical) in the side view; NaN in,
/// NaN out.
[[nodiscard]] Ellipse2d ProjectEllipsoidToXZ(const std::array<double, 3>& semi_axes,
                                             const std::array<double, 9>& axes_col_major);

/// Body pitch about y_W [rad] (+ = nose down, MODEL.md) from q_WB: the angle of
/// x_B in the x-z plane of W. NaN for a non-finite or zero quaternion.
[[nodiscard]] double BodyPitchRad(const Quat& q_WB);

/// Where things were drawn in the last frame, so tests and tools can measure.
struct Layout {
  cv::Rect banner;
  cv::Rect side_view;
  cv::Rect prediction_panel;  ///< the strip "ahead of the rover"
  cv::Rect sigma_panel;
  cv::Rect twist_panel;
  cv::Rect wheel_panel;
  cv::Rect estimator_panel;
  cv::Rect link_panel;
  /// The ellipse overlay: a square around the body origin O in the side view
  /// that contains both ellipses (drawn clipped to side_view).
  cv::Rect ellipse_overlay;
  cv::Point2d ellipse_center_px;     ///< O in image pixels
  double px_per_newton = 0.0;        ///< force ellipse scale (0 = not drawn)
  double px_per_newton_meter = 0.0;  ///< moment ellipse scale (0 = not drawn)
  /// Rotation of B's x-z plane in the image [rad]: the ellipses are drawn in
  /// B, so an ellipse axis at elevation e in B appears at elevation
  /// e - body_pitch in the image (image y points down).
  double body_pitch_rad = 0.0;
  double px_per_meter = 0.0;  ///< side view scale
  /// Half angle of the gamma 1-sigma band drawn at each contact direction
  /// [rad], per pod [front, central, rear]; 0 = not drawn.
  std::array<double, 3> gamma_band_half_angle_rad{0.0, 0.0, 0.0};
  /// The "DEGRADED: uncertain estimate" badge (empty when the estimate is not
  /// uncertain).
  cv::Rect uncertain_badge;
  /// The estimator panel's cond(D) value and SINGULAR flag (empty when not singular),
  /// from the baseline up by the text height.
  cv::Rect condition_value;
  cv::Rect singular_label;
  /// The prediction strip: its plot (distance 0 at the left edge), the warning
  /// line's coloured box (empty when there is no warning), how many riser markers
  /// were drawn, and whether the prediction was drawn as stale.
  cv::Rect prediction_plot;
  cv::Rect prediction_warning;
  int prediction_riser_markers = 0;
  bool prediction_stale = false;
  /// Strings drawn in a font size the glyph cache does not hold (drawn in
  /// the nearest size it does); 0 unless a panel uses a new size.
  int uncached_text = 0;
};

/// Colors (BGR) of the elements tests look for. The force ellipse color is not
/// used by anything else inside the overlay region.
namespace colors {
inline const cv::Scalar kBackground{24, 24, 24};
inline const cv::Scalar kForceEllipse{255, 0, 255};    // magenta
inline const cv::Scalar kMomentEllipse{255, 255, 0};   // cyan
inline const cv::Scalar kUncertainBadge{0, 120, 255};  // orange
/// The prediction strip's stability curve and warning line, by band: ok (at or above
/// the prediction's stability_warn), warn, critical (below its stability_critical);
/// grey for the stale box.
inline const cv::Scalar kPredictionOk{90, 200, 90};        // green
inline const cv::Scalar kPredictionWarn{0, 190, 255};      // amber
inline const cv::Scalar kPredictionCritical{40, 40, 220};  // red
inline const cv::Scalar kPredictionUnknown{120, 120, 120};
}  // namespace colors

/// A prediction older than this is drawn as stale [s] (the vehicle sends 5 Hz).
inline constexpr double kPredictionStaleS = 1.0;

/// Banner color per mode: DRIVING green, STOPPED / STOPPED_NO_COMMAND amber,
/// ESTOP red, DEGRADED orange, STARTING and NO DATA grey.
[[nodiscard]] cv::Scalar ModeColor(Mode mode);

namespace render_detail {

/// Storage of the renderer's rasteriser (src/raster.hpp), allocated once at
/// construction and reused by every frame: coverage is one float per pixel.
struct RasterScratch {
  RasterScratch(int max_width, int max_height);
  int max_width;
  int max_height;
  std::vector<float> coverage;       ///< max_width x max_height, zero between shapes
  std::vector<float> row_coverage;   ///< one row of a filled polygon
  std::vector<float> row_interior;   ///< one row's fully covered runs, as differences
  std::vector<cv::Point2d> outline;  ///< ellipse outline points
};

/// The labels of the fields a frame drew as "no data". The strings' storage
/// is kept from frame to frame (Clear() moves them to a spare pool), so a
/// steady-state frame does not allocate for them.
class NoDataList {
 public:
  explicit NoDataList(std::size_t capacity);
  void Clear();
  void Add(const char* label);
  [[nodiscard]] const std::vector<std::string>& labels() const { return labels_; }

 private:
  std::vector<std::string> labels_;
  std::vector<std::string> spare_;
};

}  // namespace render_detail

class DashboardRenderer {
 public:
  explicit DashboardRenderer(DashboardOptions options = {});

  /// Renders into an internal buffer and returns it; valid until the next
  /// Render(). After the first frame (which may grow the point buffers to the
  /// terrain's and the timeline's size) a frame allocates nothing: text comes
  /// from a glyph cache built at construction and shapes from the renderer's
  /// own rasteriser (test/alloc_test.cpp).
  const cv::Mat& Render(const DashboardInput& input);

  [[nodiscard]] const Layout& layout() const { return layout_; }
  /// Labels of the fields the last frame drew as "no data" (for tests and
  /// the app's log), e.g. "sigma", "wheel_rate_measured[2]".
  [[nodiscard]] const std::vector<std::string>& no_data_fields() const { return no_data_.labels(); }
  [[nodiscard]] const DashboardOptions& options() const { return options_; }

 private:
  class Frame;
  /// Buffers the panels reuse from frame to frame (terrain profile, its
  /// filled area, one timeline series, the rasteriser's coverage).
  struct Scratch {
    Scratch(int width, int height) : raster(width, height) {}
    std::vector<cv::Point> terrain_px;
    std::vector<cv::Point> terrain_fill_px;
    std::vector<cv::Point> series_px;
    render_detail::RasterScratch raster;
  };
  DashboardOptions options_;
  cv::Mat canvas_;
  Layout layout_;
  render_detail::NoDataList no_data_;
  Scratch scratch_;
};

}  // namespace rover::dashboard
