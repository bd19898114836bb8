#pragma once
// What a recording made on the vehicle's host says about teleop over a link: how long
// each command took to reach the wheels, and what the vehicle did around a cut. Read
// from the recorder's MCAP (rt/rover/cmd and rt/rover/state, both as they reached the
// vehicle's host); the hosts are namespaces of one machine, so the operator's and the
// vehicle's stamps are on one clock.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "rover/common/stats.hpp"
#include "rover/dds/cdr.hpp"
#include "rover/idl/topics.hpp"
#include "rover/mcap/reader.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::testing {

struct LinkCommand {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;  ///< the operator's stamp
  bool enable = false;
};

struct LinkState {
  std::int64_t stamp_ns = 0;
  std::uint64_t last_command_seq = 0;
  double command_age_s = -1.0;
  double max_wheel_command_radps = 0.0;
  msg::VehicleMode mode = msg::MODE_STARTING;
  double x_m = 0.0;
};

struct LinkRecording {
  std::vector<LinkCommand> commands;  ///< in log order
  std::vector<LinkState> states;      ///< rt/rover/state, in log order
};

/// The commands and states of `vehicle_id` in the file; empty when it does not open.
inline LinkRecording ReadLinkRecording(const std::string& path, const std::string& vehicle_id = "rover1") {
  LinkRecording out;
  mcap::Reader reader;
  if (!reader.Open(path).ok()) return out;
  mcap::ReadMessagesOptions options;
  options.topics = {std::string(topics::kRoverCmd.name), std::string(topics::kState.name)};
  (void)reader.ReadMessages(options, [&](const mcap::MessageView& m) {
    if (m.channel.topic == topics::kRoverCmd.name) {
      const auto c = dds::FromCdr<msg::BodyTwistCommand>(m.message.data, m.message.data_size);
      if (c.ok() && c->vehicle_id() == vehicle_id)
        out.commands.push_back({c->seq(), c->stamp_ns(), c->enable()});
      return true;
    }
    const auto s = dds::FromCdr<msg::VehicleState>(m.message.data, m.message.data_size);
    if (!s.ok() || s->vehicle_id() != vehicle_id) return true;
    double wheel = 0.0;
    for (double w : s->wheel_rate_command_radps()) wheel = std::max(wheel, std::abs(w));
    out.states.push_back(
        {s->stamp_ns(), s->last_command_seq(), s->command_age_s(), wheel, s->mode(), s->position_w_m().x()});
    return true;
  });
  return out;
}

/// Command -> wheels [s], one per command a state names (directly or through a newer
/// one): the first state whose last_command_seq is at least the command's, minus the
/// command's stamp. A command lost on the link counts with the delay of the one that
/// replaced it, as the vehicle saw that intent. Commands from before the vehicle's first
/// accepted one are left out: they were sent while the two were still discovering each
/// other.
inline std::vector<double> CommandToWheelS(const LinkRecording& r) {
  std::vector<double> delays;
  std::uint64_t first_accepted = 0;
  for (const LinkState& s : r.states) {
    if (s.last_command_seq != 0) {
      first_accepted = s.last_command_seq;
      break;
    }
  }
  std::size_t k = 0;
  for (const LinkCommand& c : r.commands) {
    if (first_accepted == 0 || c.seq < first_accepted) continue;
    while (k < r.states.size() && r.states[k].last_command_seq < c.seq) ++k;
    if (k == r.states.size()) break;
    delays.push_back(static_cast<double>(r.states[k].stamp_ns - c.stamp_ns) * 1e-9);
  }
  return delays;
}

}  // namespace rover::testing
