#pragma once
// Plain input of the dashboard renderer. These structs mirror the wire types
// rover::msg::VehicleState, VehicleDescription, Diagnostics and Prediction
// (idl/msg/rover_msgs.idl) field by field, without depending on DDS or the
// generated code: the operator app converts at the edge.
//
// Missing data convention: every double defaults to NaN and every has_* flag
// to false; the renderer draws "no data" for any non-finite value or absent
// block, never throws and never crashes. Twists are the model's body twist V_WB_B
// (rover/model/spatial.hpp), every coordinate NaN until a state arrives.
#include "rover/model/spatial.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace rover::dashboard {

inline constexpr double kNoData = std::numeric_limits<double>::quiet_NaN();

/// rover::msg::VehicleMode plus kNoState (no state received yet: "NO DATA").
enum class Mode { kNoState, kStarting, kDriving, kStopped, kStoppedNoCommand, kEstop, kDegraded };
[[nodiscard]] std::string_view ModeName(Mode mode);

struct Vec3 {
  double x = kNoData;
  double y = kNoData;
  double z = kNoData;
};

/// Unit quaternion (w, x, y, z); need not be normalized exactly.
struct Quat {
  double w = kNoData;
  double x = kNoData;
  double y = kNoData;
  double z = kNoData;
};

/// Passive-joint estimate of one end pod (rover::msg::EndPodEstimate).
struct EndPodView {
  double alpha_rad = kNoData;        ///< pitch joint, + = nose down (MODEL.md)
  double beta_rad = kNoData;         ///< roll joint
  double gamma_rad = kNoData;        ///< contact angle, pod -> K
  double alpha_sigma_rad = kNoData;  ///< 1-sigma: sqrt(covariance[0])
  double beta_sigma_rad = kNoData;   ///< 1-sigma: sqrt(covariance[5])
  double gamma_sigma_rad = kNoData;  ///< sqrt(gamma_variance_rad2)
  bool has_contact = false;          ///< in_contact is meaningful
  bool in_contact = false;
};

/// rover::msg::TractionEllipsoid (MODEL.md "Statics and the traction ellipsoid").
struct TractionView {
  double wheel_torque_limit_nm = kNoData;
  std::array<double, 3> force_semi_axes_n{kNoData, kNoData, kNoData};
  std::array<double, 3> moment_semi_axes_nm{kNoData, kNoData, kNoData};
  /// Unit axes of the moment ellipsoid in B, column-major (axis k = [3k, 3k+2]).
  std::array<double, 9> moment_axes_b{kNoData, kNoData, kNoData, kNoData, kNoData,
                                      kNoData, kNoData, kNoData, kNoData};
  std::array<double, 2> sagittal_semi_axes_n{kNoData, kNoData};  ///< major, minor [N]
  double sagittal_major_angle_rad = kNoData;  ///< elevation of the major axis, +x_B toward +z_B
};

/// Confidence of the configuration estimate (VehicleState's pod_slip_mps,
/// pod_slipping, gamma_sigma_rad, estimate_uncertain), per pod in the order
/// [front, central, rear].
struct ConfidenceView {
  std::array<double, 3> pod_slip_mps{kNoData, kNoData, kNoData};  ///< + = wheels faster than the axle
  std::array<bool, 3> pod_slipping{false, false, false};
  std::array<double, 3> gamma_sigma_rad{kNoData, kNoData, kNoData};  ///< 1-sigma of each contact angle
  bool estimate_uncertain = false;                                   ///< the vehicle drives degraded on it
};

/// rover::msg::VehicleState.
struct VehicleView {
  bool has_state = false;  ///< false: nothing received yet, everything renders "no data"
  std::string vehicle_id;
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  Mode mode = Mode::kNoState;
  std::string mode_detail;
  bool singular = false;
  double b_min_abs = kNoData;
  double d_condition = kNoData;
  model::Twist commanded = model::Twist::Constant(kNoData);
  model::Twist limited = model::Twist::Constant(kNoData);
  model::Twist measured = model::Twist::Constant(kNoData);
  double slip_residual_mps = kNoData;
  double saturation_scale = kNoData;
  std::array<double, 6> wheel_rate_command_radps{kNoData, kNoData, kNoData, kNoData, kNoData, kNoData};
  std::array<double, 6> wheel_rate_measured_radps{kNoData, kNoData, kNoData, kNoData, kNoData, kNoData};
  EndPodView front;  ///< pod 1
  EndPodView rear;   ///< pod 2
  double gamma0_rad = kNoData;
  double sigma = kNoData;    ///< physical traction index sqrt(det(Gf Gf^T)) (paper eq. 12)
  double sigma_c = kNoData;  ///< contact-direction index, dimensionless, in [0, 1.5]
  TractionView traction;
  double climb_step_height_m = kNoData;
  double climb_margin = kNoData;  ///< >= 1 climbable
  Vec3 position_w_m;
  Quat orientation_wb;
  double command_age_s = kNoData;  ///< vehicle's view; < 0 = never received
  std::string command_source;
  uint64_t last_command_seq = 0;
  bool estop_latched = false;
  ConfidenceView confidence;
};

/// rover::msg::PodGeometry.
struct PodGeometryView {
  Vec3 pivot_b_m;   ///< J_j in B
  Vec3 axle_pod_m;  ///< C_j from J_j, in P_j
};

/// rover::msg::VehicleDescription. Without it the side view uses MODEL.md's
/// default geometry and says so.
struct DescriptionView {
  bool has_description = false;
  std::string model_name;
  double wheel_radius_m = kNoData;
  double half_track_m = kNoData;
  Vec3 central_axle_b_m;  ///< C_0 in B
  PodGeometryView front;
  PodGeometryView rear;
  double wheel_rate_limit_radps = kNoData;
  double wheel_torque_limit_nm = kNoData;
  std::array<double, 3> max_linear_mps{kNoData, kNoData, kNoData};
  std::array<double, 3> max_angular_radps{kNoData, kNoData, kNoData};
  double state_rate_hz = kNoData;
  double cmd_timeout_s = kNoData;
  std::string terrain_name;
  /// Sagittal terrain profile in W (x forward, z up) [m]; empty = unknown.
  std::vector<double> terrain_x_m;
  std::vector<double> terrain_z_m;
};

/// rover::msg::Diagnostics (the subset the dashboard shows).
struct DiagnosticsView {
  bool has_diagnostics = false;
  double loop_rate_hz = kNoData;
  double period_p99_s = kNoData;
  double compute_p99_s = kNoData;
  uint64_t missed_deadlines = 0;
  uint64_t watchdog_trips = 0;
  uint64_t rejected_total = 0;  ///< nonfinite + stale + old seq
};

/// Capacities of the prediction's sequences (rover::msg::Prediction's bounds): fixed
/// arrays, so copying a prediction into the input allocates nothing for them.
inline constexpr std::size_t kMaxPredictedSamples = 31;  ///< 1.5 m every 5 cm, both ends
inline constexpr std::size_t kMaxRisersAhead = 6;

/// One rover::msg::PredictedConfiguration, the fields the strip draws.
struct PredictedSampleView {
  double distance_m = kNoData;  ///< the central axle's travel from now [m]
  bool placed = false;          ///< false: no configuration reaches the path
  /// Each pod stands on traced ground (else extrapolated), [front, central, rear].
  std::array<bool, 3> known{false, false, false};
  double stability = kNoData;  ///< 1 = as on flat ground, 0 = tipping
  double sigma_c = kNoData;
  bool saturates = false;  ///< the command needs more than the wheel rate limit there
};

/// One rover::msg::RiserAhead.
struct RiserView {
  int pod = 0;                    ///< 0 central, 2 rear (the model's pod index)
  double height_m = kNoData;      ///< > 0 riser, < 0 drop
  bool complete = true;           ///< false: the front pod is still on it
  double distance_m = kNoData;    ///< of the pod's axle to its foot [m]
  double time_s = kNoData;        ///< < 0: the rover stands
  double climb_margin = kNoData;  ///< >= 1 climbable, capped at 10
  bool climbable = false;
};

/// rover::msg::Prediction (rt/rover/prediction) of the selected vehicle.
struct PredictionView {
  bool has_prediction = false;  ///< false: none received yet ("no prediction")
  bool valid = false;           ///< false: the vehicle has none; reason says why
  std::string reason;
  uint64_t seq = 0;
  /// now - when the newest prediction was received [s] (the app fills it).
  double age_s = kNoData;
  double known_ahead_m = kNoData;  ///< traced path ahead of the central axle [m]
  double min_stability = kNoData;
  double min_stability_distance_m = kNoData;
  /// The vehicle's thresholds of the tip-over stability (the force-angle measure over its
  /// flat-ground value, docs/ASSIST.md "Warnings"): it warns below the first and is
  /// critical below the second. The strip draws its bands at these values.
  double stability_warn = kNoData;
  double stability_critical = kNoData;
  std::size_t n_samples = 0;  ///< samples[0, n_samples) are filled, ordered by distance
  std::array<PredictedSampleView, kMaxPredictedSamples> samples{};
  std::size_t n_risers = 0;
  std::array<RiserView, kMaxRisersAhead> risers{};
  std::string warning;    ///< the most urgent warning line ("" when none)
  int warning_level = 0;  ///< 0 none, 1 warn, 2 critical
};

/// Link health as the operator measures it (the app fills this).
struct LinkHealth {
  double state_rate_hz = kNoData;  ///< received state rate
  /// One-way latency of the newest state: receive time - stamp_ns, corrected by the
  /// clock offset when clock_synced (else with the offset in it).
  double state_latency_s = kNoData;
  bool clock_synced = false;
  double clock_offset_s = kNoData;      ///< the vehicle's clock minus ours
  double rtt_s = kNoData;               ///< median round trip command -> state
  double state_loss = kNoData;          ///< lost share of states (seq gaps), 0..1
  int state_stride = 1;                 ///< seq step of the stream (N on the decimated one)
  double state_age_s = kNoData;         ///< now - last state received
  double newest_state_age_s = kNoData;  ///< now - the newest state's stamp + the offset (clock_synced)
  double command_rate_hz = kNoData;     ///< operator's own publish rate
  uint64_t commands_sent = 0;
  std::string input_source;  ///< "mission", "keyboard", "joystick"
  std::string input_detail;  ///< e.g. "segment 3/7", speed line
};

/// One point of the timelines.
struct HistorySample {
  double t_s = kNoData;  ///< any monotonic time base [s]; the newest sample is "now"
  double sigma = kNoData;
  double sigma_c = kNoData;
};

/// Fixed-capacity ring of recent samples (oldest first). Push is O(1) and does
/// not allocate after construction.
class History {
 public:
  explicit History(std::size_t capacity = 1500);  ///< 30 s at 50 Hz
  void Push(const HistorySample& sample);
  void Clear();
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return buffer_.size(); }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  /// i = 0 is the oldest sample; precondition (ROVER_CHECK): i < size().
  [[nodiscard]] const HistorySample& operator[](std::size_t i) const;
  /// The newest sample; precondition: not empty().
  [[nodiscard]] const HistorySample& back() const { return (*this)[size_ - 1]; }

 private:
  std::vector<HistorySample> buffer_;
  std::size_t head_ = 0;  ///< index of the oldest sample
  std::size_t size_ = 0;
};

/// Everything one frame shows.
struct DashboardInput {
  VehicleView state;
  DescriptionView description;
  DiagnosticsView diagnostics;
  PredictionView prediction;
  LinkHealth link;
  const History* history = nullptr;  ///< not owned; null = no timeline data
  int64_t wall_ns = 0;               ///< clock shown in the banner (0 = hidden)
};

}  // namespace rover::dashboard
