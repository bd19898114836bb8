#pragma once
// rover-link-emulator's run (docs/LINKS.md): the queue bound, the qdisc and rules in
// place ("link: ready"), then one loop over the queue's socket, a signalfd and the next
// release time; everything removed again on SIGINT / SIGTERM, and the counters printed.
#include <cstdint>
#include <string>

#include "link_profile.hpp"

namespace rover::link {

struct EmulatorOptions {
  LinkProfile profile;
  std::string interface = "eth0";
  std::uint16_t queue_num = 0;
  std::uint64_t seed = 1;
};

/// Blocks the signals the run reads (SIGINT, SIGTERM, SIGHUP, SIGUSR1, SIGUSR2) so that
/// one arriving during the set-up waits for the loop; call first, before any thread.
void BlockRunSignals();

/// Sets up, runs until a stop signal, tears down. The exit code: 0 after a clean stop, 1
/// when the machine refuses (not root, no NFQUEUE, a qdisc already there), 2 for an
/// interface that does not exist; the reason on stderr.
[[nodiscard]] int RunEmulator(const EmulatorOptions& options);

}  // namespace rover::link
