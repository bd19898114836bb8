// The renderer's entry points and the frame's layout; the panels are drawn in
// panel_*.cpp (one file per panel), the shared helpers are in frame.hpp.
#include <exception>

#include "frame.hpp"
#include "rover/dashboard/renderer.hpp"

namespace rover::dashboard {

cv::Scalar ModeColor(Mode mode) {
  switch (mode) {
    case Mode::kDriving: return {60, 180, 60};  // green
    case Mode::kStopped:
    case Mode::kStoppedNoCommand: return {0, 190, 255};  // amber
    case Mode::kEstop: return {40, 40, 220};             // red
    case Mode::kDegraded: return {0, 120, 255};          // orange
    case Mode::kStarting:
    case Mode::kNoState: return {128, 128, 128};  // grey
  }
  return {128, 128, 128};
}

Ellipse2d ProjectEllipsoidToXZ(const std::array<double, 3>& semi_axes,
                               const std::array<double, 9>& axes_col_major) {
  // M = sum_k s_k^2 [u_kx u_kz]^T [u_kx u_kz]; the projection's semi-axes are
  // sqrt(eig(M)) and its major axis the top eigenvector.
  double m_xx = 0.0;
  double m_xz = 0.0;
  double m_zz = 0.0;
  for (double v : axes_col_major) {
    if (!Ok(v)) return {};  // a broken axis set is no data, even in its y entries
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const double s = semi_axes[k];
    const double ux = axes_col_major[3 * k];
    const double uz = axes_col_major[3 * k + 2];
    if (!Ok(s) || !Ok(ux) || !Ok(uz) || s < 0.0) return {};
    m_xx += s * s * ux * ux;
    m_xz += s * s * ux * uz;
    m_zz += s * s * uz * uz;
  }
  const double mean = 0.5 * (m_xx + m_zz);
  const double radius = std::hypot(0.5 * (m_xx - m_zz), m_xz);
  Ellipse2d e;
  e.major = std::sqrt(std::max(mean + radius, 0.0));
  e.minor = std::sqrt(std::max(mean - radius, 0.0));
  e.angle_rad = 0.5 * std::atan2(2.0 * m_xz, m_xx - m_zz);
  return e;
}

double BodyPitchRad(const Quat& q) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!Ok(n) || n < 1e-9) return kNoData;
  const double w = q.w / n;
  const double x = q.x / n;
  const double y = q.y / n;
  const double z = q.z / n;
  // x_B in W is R_WB's first column; with x_B = (cos p, ., -sin p), p = nose-down pitch.
  const double xb_x = 1.0 - 2.0 * (y * y + z * z);
  const double xb_z = 2.0 * (x * z - w * y);
  return std::atan2(-xb_z, xb_x);
}

void DashboardRenderer::Frame::Draw() {
  rs_.Clear(colors::kBackground);
  layout_ = Layout{};
  layout_.banner = layout::kBanner;
  layout_.side_view = layout::kSideView;
  layout_.prediction_panel = layout::kPredictionPanel;
  layout_.sigma_panel = layout::kSigmaPanel;
  layout_.twist_panel = layout::kTwistPanel;
  layout_.wheel_panel = layout::kWheelPanel;
  layout_.estimator_panel = layout::kEstimatorPanel;
  layout_.link_panel = layout::kLinkPanel;
  Banner();
  SideView();
  PredictionPanel();
  SigmaPanel();
  TwistPanel();
  WheelPanel();
  EstimatorPanel();
  LinkPanel();
}

namespace render_detail {

NoDataList::NoDataList(std::size_t capacity) {
  // Longer than every label, so assigning one reuses the storage.
  constexpr std::size_t kLabelCapacity = 40;
  labels_.reserve(capacity);
  spare_.reserve(capacity);
  for (std::size_t i = 0; i < capacity; ++i) {
    spare_.emplace_back();
    spare_.back().reserve(kLabelCapacity);
  }
}

void NoDataList::Clear() {
  // Moving a string moves its buffer; the moved-from husks hold none.
  for (std::string& s : labels_) spare_.push_back(std::move(s));
  labels_.clear();
}

void NoDataList::Add(const char* label) {
  if (spare_.empty()) {
    labels_.emplace_back(label);  // beyond the preallocated count: allocates, still correct
    return;
  }
  labels_.push_back(std::move(spare_.back()));
  spare_.pop_back();
  labels_.back().assign(label);
}

}  // namespace render_detail

DashboardRenderer::DashboardRenderer(DashboardOptions options)
    : options_(std::move(options)),
      canvas_(kHeight, kWidth, CV_8UC3),
      no_data_(128),
      scratch_(kWidth, kHeight) {
  (void)GlyphCache::Instance();  // built here, not in the first frame
}

const cv::Mat& DashboardRenderer::Render(const DashboardInput& input) {
  no_data_.Clear();
  try {
    Frame frame(options_, input, canvas_, layout_, no_data_, scratch_);
    frame.Draw();
  } catch (const std::exception& e) {
    // Last line of defence: inputs are validated field by field, but a frame
    // must never take the operator down. Show the failure instead.
    canvas_.setTo(colors::kBackground);
    no_data_.Clear();
    no_data_.Add("render_error");
    TextBuf t;
    t << "render error: " << e.what();
    GlyphCache::Instance().Draw(canvas_, t, {20, 360}, 0.5, 1, kNoDataColor);
  }
  return canvas_;
}

}  // namespace rover::dashboard
