#include "link_profile.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace rover::link {
namespace {

// Above any radio or Wi-Fi: beyond it, a typo (a rate in bit/s given as kbit/s).
constexpr double kMaxRateKbit = 10e6;
// A minute one way: beyond it, a typo (seconds given as milliseconds).
constexpr double kMaxDelayMs = 60e3;
// Frames the queue holds at least, so that a short delay still leaves room for a burst.
constexpr int kMinQueueFrames = 4;
constexpr int kBurstFrames = 2;

Status Invalid(std::string message) { return {StatusCode::kInvalidArgument, std::move(message)}; }

}  // namespace

std::vector<std::string> ProfileNames() { return {"wifi", "radio", "cut"}; }

std::optional<LinkProfile> NamedProfile(std::string_view name) {
  if (name == "wifi") return LinkProfile{"wifi", 2000.0, 20.0, 0.0, 0.01, std::nullopt};
  const LinkProfile radio{"radio", 500.0, 150.0, 30.0, 0.05, std::nullopt};
  if (name == "radio") return radio;
  if (name == "cut") {
    LinkProfile cut = radio;
    cut.name = "cut";
    cut.cut = CutSchedule{};
    return cut;
  }
  return std::nullopt;
}

Status ValidateProfile(const LinkProfile& p) {
  if (!std::isfinite(p.rate_kbit) || p.rate_kbit <= 0.0 || p.rate_kbit > kMaxRateKbit) {
    return Invalid(
        fmt::format("--rate-kbit {}: the rate must be > 0 and at most {} kbit/s", p.rate_kbit, kMaxRateKbit));
  }
  if (!std::isfinite(p.delay_ms) || p.delay_ms < 0.0 || p.delay_ms > kMaxDelayMs) {
    return Invalid(fmt::format("--delay-ms {}: the delay must be in [0, {}] ms", p.delay_ms, kMaxDelayMs));
  }
  if (!std::isfinite(p.jitter_ms) || p.jitter_ms < 0.0 || p.jitter_ms > p.delay_ms) {
    return Invalid(fmt::format("--jitter-ms {}: the jitter must be in [0, delay = {}] ms (no negative delay)",
                               p.jitter_ms, p.delay_ms));
  }
  if (!std::isfinite(p.loss) || p.loss < 0.0 || p.loss > 1.0) {
    return Invalid(fmt::format("--loss {}: the loss is a probability in [0, 1]", p.loss));
  }
  if (p.cut) {
    if (!std::isfinite(p.cut->after_s) || p.cut->after_s < 0.0) {
      return Invalid(fmt::format("--cut-after {}: the cut starts at >= 0 s", p.cut->after_s));
    }
    if (!std::isfinite(p.cut->for_s) || p.cut->for_s <= 0.0) {
      return Invalid(fmt::format("--cut-for {}: the cut lasts > 0 s", p.cut->for_s));
    }
  }
  return Status::Ok();
}

Result<LinkProfile> MakeProfile(std::string_view name, const ProfileOverrides& o) {
  std::optional<LinkProfile> named = NamedProfile(name);
  if (!named) {
    return Invalid(fmt::format("--profile {}: no such profile ({})", name, fmt::join(ProfileNames(), ", ")));
  }
  LinkProfile p = *named;
  p.rate_kbit = o.rate_kbit.value_or(p.rate_kbit);
  p.delay_ms = o.delay_ms.value_or(p.delay_ms);
  p.jitter_ms = o.jitter_ms.value_or(p.jitter_ms);
  p.loss = o.loss.value_or(p.loss);
  if (o.cut_after_s || o.cut_for_s) {
    CutSchedule cut = p.cut.value_or(CutSchedule{});
    cut.after_s = o.cut_after_s.value_or(cut.after_s);
    cut.for_s = o.cut_for_s.value_or(cut.for_s);
    p.cut = cut;
  }
  if (Status s = ValidateProfile(p); !s.ok()) return s;
  return p;
}

TbfSettings TbfFor(const LinkProfile& p, int mtu) {
  const double frame = static_cast<double>(mtu + kEthernetHeaderBytes);
  const double rate_bit_s = p.rate_kbit * 1000.0;
  const double delay_bytes = rate_bit_s / 8.0 * p.delay_ms / 1000.0;
  TbfSettings t;
  t.rate_bit_s = static_cast<std::uint64_t>(std::llround(rate_bit_s));
  t.burst_bytes = static_cast<std::uint32_t>(kBurstFrames * frame);
  t.limit_bytes = static_cast<std::uint32_t>(std::llround(std::max(delay_bytes, kMinQueueFrames * frame)));
  return t;
}

std::string Describe(const LinkProfile& p) {
  std::string text = fmt::format("{} kbit/s, {} ms", p.rate_kbit, p.delay_ms);
  if (p.jitter_ms > 0.0) text += fmt::format(" ± {} ms", p.jitter_ms);
  text += fmt::format(", {} % loss", p.loss * 100.0);
  if (p.cut) text += fmt::format(", cut for {} s after {} s", p.cut->for_s, p.cut->after_s);
  return text;
}

}  // namespace rover::link
