// The link health panel: command age; state rate and loss; one-way latency, round trip
// and clock offset; state age; operator; vehicle loop.
#include "frame.hpp"

namespace rover::dashboard {

void DashboardRenderer::Frame::LinkPanel() {
  const cv::Rect& r = layout_.link_panel;
  PanelFrame(r, "link health");
  const int x0 = r.x + 8;
  const int xv = r.x + 130;
  const LinkHealth& l = in_.link;
  constexpr int kRow = 17;  // six rows in the panel
  int y = r.y + 36;
  Text("command age", {x0, y}, 0.42, kDim);
  const double age = s_.has_state ? s_.command_age_s : kNoData;
  const double timeout = d_.cmd_timeout_s;
  if (Ok(age) && age < 0.0) {
    Text("never received", {xv, y}, 0.42, kWarn);
  } else if (Ok(age)) {
    const cv::Scalar col = Ok(timeout) ? (age > timeout ? kBad : age > 0.5 * timeout ? kWarn : kGood) : kText;
    TextBuf t;
    t.Fixed(age * 1e3, 0) << " ms";
    if (Ok(timeout)) {
      t << " (timeout ";
      t.Fixed(timeout * 1e3, 0) << " ms)";
    }
    Text(t, {xv, y}, 0.42, col);
  } else {
    MarkNoData("command_age");
    Text("no data", {xv, y}, 0.42, kNoDataColor);
  }
  if (s_.has_state) {
    TextBuf t;
    t << (s_.command_source.empty() ? std::string_view("no source") : std::string_view(s_.command_source))
      << "  seq ";
    t.Int(s_.last_command_seq);
    Text(t, {xv + 230, y}, 0.4, kDim);
  }
  y += kRow;
  Text("state rate", {x0, y}, 0.42, kDim);
  // The decimated stream's nominal rate: the vehicle's state rate over its stride.
  const double nominal = Ok(d_.state_rate_hz) ? d_.state_rate_hz / l.state_stride : kNoData;
  const cv::Scalar rate_col =
      Ok(l.state_rate_hz) && Ok(nominal) ? (l.state_rate_hz < 0.8 * nominal ? kWarn : kGood) : kText;
  Value("state_rate", l.state_rate_hz, 1, "Hz", {xv, y}, 0.42, rate_col);
  if (Ok(nominal)) {
    TextBuf t;
    t << "(nominal ";
    t.Fixed(nominal, 0) << ")";
    Text(t, {xv + 80, y}, 0.4, kDim);
  }
  Text("loss", {xv + 190, y}, 0.42, kDim);
  Value("state_loss", Ok(l.state_loss) ? l.state_loss * 1e2 : kNoData, 1, "%", {xv + 255, y}, 0.42,
        Ok(l.state_loss) && l.state_loss > 0.1 ? kWarn : kText);
  y += kRow;
  // One-way latency with the clock offset taken out once a round trip measured it;
  // before that "(+offset)" says the figure still holds the two clocks' difference.
  Text(l.clock_synced ? "latency" : "latency (+offset)", {x0, y}, 0.42, kDim);
  Value("state_latency", Ok(l.state_latency_s) ? l.state_latency_s * 1e3 : kNoData, 1, "ms", {xv, y}, 0.42);
  Text("RTT", {xv + 100, y}, 0.42, kDim);
  Value("rtt", Ok(l.rtt_s) ? l.rtt_s * 1e3 : kNoData, 0, "ms", {xv + 135, y}, 0.42);
  Text("clock", {xv + 215, y}, 0.42, kDim);
  Value("clock_offset", Ok(l.clock_offset_s) ? l.clock_offset_s * 1e3 : kNoData, 1, "ms", {xv + 260, y},
        0.42);
  y += kRow;
  Text("state age", {x0, y}, 0.42, kDim);
  Value("state_age", Ok(l.state_age_s) ? l.state_age_s * 1e3 : kNoData, 0, "ms", {xv, y}, 0.42,
        Ok(l.state_age_s) && l.state_age_s > 0.5 ? kBad : kText);
  // How old what the dashboard shows is: the newest state's stamp on our clock (once
  // the clock offset is known), the link's latency included.
  if (Ok(l.newest_state_age_s)) {
    Text("data", {xv + 70, y}, 0.4, kDim);
    Value("newest_state_age", l.newest_state_age_s * 1e3, 0, "ms", {xv + 106, y}, 0.42,
          l.newest_state_age_s > 0.5 ? kBad : kText);
  }
  Text("e-stop", {xv + 190, y}, 0.42, kDim);
  if (s_.has_state) {
    Text(s_.estop_latched ? "LATCHED" : "clear", {xv + 255, y}, 0.42, s_.estop_latched ? kBad : kGood);
  } else {
    Text("no data", {xv + 255, y}, 0.42, kNoDataColor);
  }
  y += kRow;
  LinkOperatorRow(x0, xv, y);
  LinkVehicleLoopRow(x0, xv, y + kRow);
}

void DashboardRenderer::Frame::LinkOperatorRow(int x0, int xv, int y) {
  const LinkHealth& l = in_.link;
  Text("operator", {x0, y}, 0.42, kDim);
  {
    TextBuf op;
    op << (l.input_source.empty() ? std::string_view("-") : std::string_view(l.input_source));
    if (!l.input_detail.empty()) op << ": " << l.input_detail;
    op.Ellipsize(34, 31);
    Text(op, {xv, y}, 0.42, kText);
    TextBuf sent;
    sent << "sent ";
    sent.Int(l.commands_sent);
    if (Ok(l.command_rate_hz)) {
      sent << " @ ";
      sent.Fixed(l.command_rate_hz, 1) << " Hz";
    }
    Text(sent, {xv + 250, y}, 0.36, kDim);
  }
}

void DashboardRenderer::Frame::LinkVehicleLoopRow(int x0, int xv, int y) {
  Text("vehicle loop", {x0, y}, 0.42, kDim);
  const DiagnosticsView& dg = in_.diagnostics;
  if (dg.has_diagnostics) {
    TextBuf t;
    if (Ok(dg.loop_rate_hz)) {
      t.Fixed(dg.loop_rate_hz, 0) << " Hz";
    } else {
      t << "? Hz";
    }
    t << "  p99 ";
    if (Ok(dg.compute_p99_s)) {
      t.Fixed(dg.compute_p99_s * 1e3, 2) << " ms";
    } else {
      t << "?";
    }
    t << "  missed ";
    t.Int(dg.missed_deadlines) << "  watchdog ";
    t.Int(dg.watchdog_trips) << "  rej ";
    t.Int(dg.rejected_total);
    Text(t, {xv, y}, 0.38, dg.missed_deadlines > 0 ? kWarn : kText);
  } else {
    MarkNoData("diagnostics");
    Text("no data", {xv, y}, 0.42, kNoDataColor);
  }
}

}  // namespace rover::dashboard
