// link_probe: UDP traffic for link_emulation_test, run inside a test host (a network
// namespace the test made): `echo` sends every datagram back, `ping` sends numbered
// datagrams to an echo at a steady interval and times the replies, `blast` sends at a
// given rate, `sink` counts what arrives. Each mode is bounded in count and time, and
// prints one JSON line at the end (times on CLOCK_MONOTONIC, the test's clock too).
#include <CLI/CLI.hpp>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rover/common/cli_config.hpp"

namespace {

// The frame around a UDP payload: IPv4 (20), UDP (8) and Ethernet (14) headers.
constexpr int kFrameOverheadBytes = 42;
constexpr int kMaxPayload = 1472;  // a 1500-byte MTU

volatile sig_atomic_t g_stop = 0;
extern "C" void OnStop(int) { g_stop = 1; }

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Common {
  int port = 9000;
  std::string to;
  int size = 64;
  double duration_s = 30.0;
};

// A UDP socket bound to `port` on every address (0: any port); -1 on failure.
int Bind(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    std::fprintf(stderr, "link_probe: bind %d: %s\n", port, std::strerror(errno));
    ::close(fd);
    return -1;
  }
  if (port != 0) std::fprintf(stderr, "listening on %d\n", port);
  return fd;
}

bool Destination(const Common& c, sockaddr_in* to) {
  *to = sockaddr_in{};
  to->sin_family = AF_INET;
  to->sin_port = htons(static_cast<std::uint16_t>(c.port));
  return ::inet_pton(AF_INET, c.to.c_str(), &to->sin_addr) == 1;
}

// Waits up to timeout_ns for the socket to be readable; false on timeout or a stop.
bool Readable(int fd, std::int64_t timeout_ns) {
  pollfd p{fd, POLLIN, 0};
  const int ms = static_cast<int>(std::max<std::int64_t>(0, (timeout_ns + 999999) / 1000000));
  return ::poll(&p, 1, ms) > 0 && (p.revents & POLLIN) != 0;
}

std::uint32_t SeqOf(const char* buf) {
  std::uint32_t seq = 0;
  std::memcpy(&seq, buf, sizeof seq);
  return ntohl(seq);
}

void Print(const nlohmann::json& j) {
  std::printf("%s\n", j.dump().c_str());
  std::fflush(stdout);
}

int Echo(const Common& c) {
  const int fd = Bind(c.port);
  if (fd < 0) return 1;
  const std::int64_t end = NowNs() + static_cast<std::int64_t>(c.duration_s * 1e9);
  std::uint64_t received = 0;
  char buf[2048];
  while (g_stop == 0 && NowNs() < end) {
    if (!Readable(fd, 100'000'000)) continue;
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(fd, buf, sizeof buf, MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &len);
    if (n <= 0) continue;
    ++received;
    (void)::sendto(fd, buf, static_cast<std::size_t>(n), 0, reinterpret_cast<const sockaddr*>(&from), len);
  }
  ::close(fd);
  Print({{"received", received}});
  return 0;
}

struct PingOptions {
  int count = 100;
  double interval_ms = 50.0;
  double linger_ms = 1000.0;  // after the last send, for the last replies
};

// Reads every reply waiting; records its arrival time; counts those behind a later one.
void TakeReplies(int fd, std::vector<std::int64_t>* recv_ns, std::int64_t* highest, int* reordered) {
  char buf[2048];
  for (;;) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n < 4) return;
    const std::uint32_t seq = SeqOf(buf);
    if (seq >= recv_ns->size() || (*recv_ns)[seq] != 0) continue;
    (*recv_ns)[seq] = NowNs();
    if (static_cast<std::int64_t>(seq) < *highest) ++*reordered;
    *highest = std::max<std::int64_t>(*highest, seq);
  }
}

int Ping(const Common& c, const PingOptions& p) {
  sockaddr_in to{};
  const int fd = Bind(0);
  if (fd < 0 || !Destination(c, &to)) return 1;
  const auto n = static_cast<std::size_t>(p.count);
  std::vector<std::int64_t> send_ns(n, 0), recv_ns(n, 0);
  std::vector<char> payload(static_cast<std::size_t>(std::clamp(c.size, 4, kMaxPayload)), 0);
  std::int64_t highest = -1;
  int reordered = 0, send_errors = 0;
  const auto interval = static_cast<std::int64_t>(p.interval_ms * 1e6);
  const std::int64_t start = NowNs();
  for (std::size_t seq = 0; seq < n && g_stop == 0; ++seq) {
    const std::int64_t at = start + static_cast<std::int64_t>(seq) * interval;
    while (NowNs() < at && g_stop == 0) {
      if (Readable(fd, at - NowNs())) TakeReplies(fd, &recv_ns, &highest, &reordered);
    }
    const std::uint32_t wire = htonl(static_cast<std::uint32_t>(seq));
    std::memcpy(payload.data(), &wire, sizeof wire);
    send_ns[seq] = NowNs();
    if (::sendto(fd, payload.data(), payload.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) <
        0) {
      ++send_errors;
    }
  }
  const std::int64_t end = NowNs() + static_cast<std::int64_t>(p.linger_ms * 1e6);
  while (NowNs() < end && g_stop == 0) {
    if (Readable(fd, end - NowNs())) TakeReplies(fd, &recv_ns, &highest, &reordered);
  }
  ::close(fd);
  const auto received = std::count_if(recv_ns.begin(), recv_ns.end(), [](std::int64_t t) { return t != 0; });
  Print({{"sent", p.count},
         {"received", received},
         {"reordered", reordered},
         {"send_errors", send_errors},
         {"send_ns", send_ns},
         {"recv_ns", recv_ns}});
  return 0;
}

int Blast(const Common& c, double rate_kbit) {
  sockaddr_in to{};
  const int fd = Bind(0);
  if (fd < 0 || !Destination(c, &to) || rate_kbit <= 0.0) return 1;
  std::vector<char> payload(static_cast<std::size_t>(std::clamp(c.size, 4, kMaxPayload)), 0);
  const double frame_bits = 8.0 * static_cast<double>(payload.size() + kFrameOverheadBytes);
  const auto interval = static_cast<std::int64_t>(frame_bits / (rate_kbit * 1000.0) * 1e9);
  const std::int64_t start = NowNs();
  const std::int64_t end = start + static_cast<std::int64_t>(c.duration_s * 1e9);
  std::uint32_t seq = 0;
  int send_errors = 0;
  for (std::int64_t at = start; at < end && g_stop == 0; at += interval, ++seq) {
    const std::int64_t wait = at - NowNs();
    if (wait > 0) {
      const timespec ts{static_cast<time_t>(wait / 1000000000), static_cast<long>(wait % 1000000000)};
      ::nanosleep(&ts, nullptr);
    }
    const std::uint32_t wire = htonl(seq);
    std::memcpy(payload.data(), &wire, sizeof wire);
    if (::sendto(fd, payload.data(), payload.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) <
        0) {
      ++send_errors;
    }
  }
  ::close(fd);
  Print({{"sent", seq}, {"send_errors", send_errors}, {"frame_bytes", payload.size() + kFrameOverheadBytes}});
  return 0;
}

int Sink(const Common& c) {
  const int fd = Bind(c.port);
  if (fd < 0) return 1;
  const std::int64_t end = NowNs() + static_cast<std::int64_t>(c.duration_s * 1e9);
  std::uint64_t received = 0, frame_bytes = 0;
  std::int64_t first_ns = 0, last_ns = 0, highest = -1;
  int reordered = 0;
  char buf[2048];
  while (g_stop == 0 && NowNs() < end) {
    if (!Readable(fd, 100'000'000)) continue;
    for (;;) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n < 4) break;
      last_ns = NowNs();
      if (received++ == 0) first_ns = last_ns;
      frame_bytes += static_cast<std::uint64_t>(n) + kFrameOverheadBytes;
      const auto seq = static_cast<std::int64_t>(SeqOf(buf));
      if (seq < highest) ++reordered;
      highest = std::max(highest, seq);
    }
  }
  ::close(fd);
  Print({{"received", received},
         {"frame_bytes", frame_bytes},
         {"first_ns", first_ns},
         {"last_ns", last_ns},
         {"reordered", reordered}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"UDP probes for the emulated-link tests (echo, ping, blast, sink)", "link_probe"};
  app.require_subcommand(1);
  Common c;
  PingOptions ping;
  double rate_kbit = 1000.0;
  CLI::App* echo = app.add_subcommand("echo", "send every datagram back");
  CLI::App* pinger = app.add_subcommand("ping", "numbered datagrams to an echo, each reply timed");
  CLI::App* blast = app.add_subcommand("blast", "datagrams at a steady rate");
  CLI::App* sink = app.add_subcommand("sink", "count what arrives");
  for (CLI::App* sub : {echo, pinger, blast, sink}) {
    sub->add_option("--port", c.port, "UDP port (listened on, or sent to)");
    sub->add_option("--size", c.size, "payload bytes");
    sub->add_option("--duration", c.duration_s, "[s] at most");
  }
  for (CLI::App* sub : {pinger, blast}) sub->add_option("--to", c.to, "IPv4 address")->required();
  pinger->add_option("--count", ping.count);
  pinger->add_option("--interval-ms", ping.interval_ms);
  pinger->add_option("--linger-ms", ping.linger_ms, "wait for replies after the last send");
  blast->add_option("--rate-kbit", rate_kbit, "[kbit/s] counted on the frames");
  if (const auto code = rover::cli::ParseFlags(app, argc, argv)) return *code;
  struct sigaction stop {};
  stop.sa_handler = OnStop;  // no SA_RESTART: a blocking poll returns
  ::sigaction(SIGINT, &stop, nullptr);
  ::sigaction(SIGTERM, &stop, nullptr);
  if (echo->parsed()) return Echo(c);
  if (pinger->parsed()) return Ping(c, ping);
  if (blast->parsed()) return Blast(c, rate_kbit);
  return Sink(c);
}
