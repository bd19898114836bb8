#pragma once
// The figures of an emulated link (docs/LINKS.md): named profiles, the flags that
// override each figure, their validation, and the token-bucket settings that follow
// from them. Pure: no system calls, unit-tested without root.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rover/common/status.hpp"

namespace rover::link {

/// Every packet dropped for `for_s` seconds, starting `after_s` seconds after the
/// link is ready.
struct CutSchedule {
  double after_s = 0.0;
  double for_s = 5.0;
};

/// One direction of a link: what a packet leaving the interface meets.
struct LinkProfile {
  std::string name;
  double rate_kbit = 0.0;          ///< [kbit/s] (1000 bit/s), counted on the frames' bytes
  double delay_ms = 0.0;           ///< one-way delay [ms], the centre of the jitter
  double jitter_ms = 0.0;          ///< [ms]: each packet's delay is uniform in delay ± jitter
  double loss = 0.0;               ///< probability of each packet being lost, in [0, 1]
  std::optional<CutSchedule> cut;  ///< a scheduled cut, if any
};

/// The command line's replacements for a profile's figures (unset = the profile's).
struct ProfileOverrides {
  std::optional<double> rate_kbit;
  std::optional<double> delay_ms;
  std::optional<double> jitter_ms;
  std::optional<double> loss;
  std::optional<double> cut_after_s;  ///< also schedules a cut on a profile without one
  std::optional<double> cut_for_s;    ///< also schedules a cut on a profile without one
};

/// The names NamedProfile knows, in the order --help lists them.
[[nodiscard]] std::vector<std::string> ProfileNames();

/// wifi, radio or cut; nullopt for any other name.
[[nodiscard]] std::optional<LinkProfile> NamedProfile(std::string_view name);

/// A kInvalidArgument Status naming the first figure out of range (and the flag that sets
/// it), else ok: rate > 0, delay >= 0, 0 <= jitter <= delay (no negative delay), loss in
/// [0, 1], a cut that starts at >= 0 s and lasts > 0 s; every figure finite.
[[nodiscard]] Status ValidateProfile(const LinkProfile& profile);

/// The named profile with the overrides applied, validated.
[[nodiscard]] Result<LinkProfile> MakeProfile(std::string_view name, const ProfileOverrides& overrides);

/// tc's token bucket filter for a profile on an interface of `mtu` bytes.
struct TbfSettings {
  std::uint64_t rate_bit_s = 0;   ///< the profile's rate
  std::uint32_t burst_bytes = 0;  ///< two full frames: a frame never waits for a token it cannot get
  /// Bytes that may wait for tokens, beyond which a packet is dropped: the profile's delay
  /// worth of bytes at its rate (a radio modem's buffer holds about one latency of
  /// traffic), and at least four full frames.
  std::uint32_t limit_bytes = 0;
};

/// Ethernet header bytes on top of the MTU: the frame the queue counts.
inline constexpr int kEthernetHeaderBytes = 14;

[[nodiscard]] TbfSettings TbfFor(const LinkProfile& profile, int mtu);

/// "500 kbit/s, 150 ms ± 30 ms, 5 % loss" (and the cut, when scheduled): for the logs.
[[nodiscard]] std::string Describe(const LinkProfile& profile);

}  // namespace rover::link
