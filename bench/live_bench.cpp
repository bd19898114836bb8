// rover-bridge live: DDS publish -> Foxglove WebSocket client receive latency, next to
// raw DDS delivery of the same samples to another process, with 1 and 10 clients,
// and the bridge's CPU per client. This process publishes rt/rover/state
// (VehicleState, stamp_ns = wall clock at write) at --rate Hz; a child `live_bench
// reader` takes the same samples over DDS; the Node client (tests/interop/ws_client,
// mode bench) takes them through the bridge and decodes them with Foxglove's CDR
// reader. Latency = receive wall time - stamp_ns (one machine, one clock). Prints a
// markdown report; numbers, no pass/fail.
//
//   live_bench --bin-dir build/bin --client-dir tests/interop/ws_client [--seconds 10]
//   live_bench ... --access   (one client, a plain server against TLS + token + client
//                              certificate: what client authentication costs)
//   live_bench reader --domain N --seconds S --out FILE   (the raw DDS peer)
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "harness.hpp"
#include "process.hpp"
#include "tls_certs.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/file.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

namespace {

using namespace std::chrono_literals;
using rover::testing::Process;

std::unique_ptr<rover::dds::Participant> MakeParticipant(int domain, const std::string& name) {
  return rover::bench::MakeParticipant("live_bench", domain, name);
}

int RunReader(int domain, double seconds, const std::string& out) {
  auto participant = MakeParticipant(domain, "live-bench-reader");
  if (!participant) return 1;
  std::mutex mutex;
  std::vector<double> latencies_us;
  std::atomic<bool> measuring{false};
  auto reader_created = rover::dds::Reader<rover::msg::VehicleStatePubSubType>::Create(
      *participant, rover::topics::kState,
      [&](const rover::msg::VehicleState& s, const rover::dds::SampleMeta&) {
        const double us = static_cast<double>(rover::SystemClock::Instance().WallNs() - s.stamp_ns()) * 1e-3;
        if (!measuring.load()) return;
        std::lock_guard<std::mutex> lock(mutex);
        latencies_us.push_back(us);
      });
  if (!reader_created.ok()) return 1;
  auto reader = std::move(reader_created).value();
  std::this_thread::sleep_for(1s);  // the same warm-up as the Node client
  measuring.store(true);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  measuring.store(false);
  std::lock_guard<std::mutex> lock(mutex);
  const rover::bench::Percentiles p = rover::bench::Summarise(latencies_us);
  nlohmann::json j = {{"samples", p.n}, {"p50_us", p.p50}, {"p99_us", p.p99}};
  std::ofstream(out) << j.dump();
  return 0;
}

/// The JSON a child wrote, or a discarded value (the report shows zeros) when
/// there is none.
nlohmann::json ReadJson(const std::string& path) {
  const auto text = rover::ReadFile(path);
  return nlohmann::json::parse(text.ok() ? *text : std::string(), nullptr, false);
}

/// One row of the report: the WebSocket clients' and the raw DDS peer's latency
/// over the same samples, and the bridge's CPU while they ran.
struct Row {
  int clients;
  nlohmann::json ws;
  nlohmann::json raw;
  double cpu_pct;
};

struct Setup {
  std::string self;  ///< this executable, for the raw DDS peer
  std::string client_dir;
  std::string url;  ///< the bridge's ws:// address
  int domain;
  double seconds;
  std::vector<std::string> client_identity;  ///< --cert/--key for a mutual-TLS server
};

/// `clients` Node clients through the bridge next to one raw DDS peer, for
/// setup.seconds; the bridge's CPU is measured after their warm-up.
Row MeasureClients(const Setup& setup, const Process& bridge, int clients) {
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(clients);
  const std::string ws_out = "/tmp/live_bench_ws_" + tag + ".json";
  const std::string raw_out = "/tmp/live_bench_raw_" + tag + ".json";
  auto raw = Process::Start({setup.self, "reader", "--domain", std::to_string(setup.domain), "--seconds",
                             std::to_string(setup.seconds), "--out", raw_out});
  std::vector<std::string> node_argv = {"/usr/bin/env",
                                        "node",
                                        setup.client_dir + "/ws_client.mjs",
                                        "--url",
                                        setup.url,
                                        "--mode",
                                        "bench",
                                        "--connections",
                                        std::to_string(clients),
                                        "--seconds",
                                        std::to_string(setup.seconds),
                                        "--out",
                                        ws_out};
  node_argv.insert(node_argv.end(), setup.client_identity.begin(), setup.client_identity.end());
  auto node = Process::Start(node_argv);
  std::this_thread::sleep_for(1500ms);  // connections made, warm-up under way
  const double c0 = rover::bench::CpuSeconds(bridge.pid());
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(setup.seconds - 1.0));
  const double cpu = rover::bench::CpuSeconds(bridge.pid()) - c0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  (void)node->Wait(std::chrono::seconds(static_cast<int>(setup.seconds) + 30));
  (void)raw->Wait(std::chrono::seconds(static_cast<int>(setup.seconds) + 30));
  return {clients, ReadJson(ws_out), ReadJson(raw_out), 100.0 * cpu / wall};
}

void PrintReport(const std::vector<Row>& rows, double idle_cpu_pct, double rate_hz, double seconds) {
  std::printf("### rover-bridge live (VehicleState at %.0f Hz, %.0f s per row)\n\n", rate_hz, seconds);
  std::printf(
      "| clients | WebSocket p50 / p99 [us] | raw DDS p50 / p99 [us] | ratio p50 / p99 | WS samples | bridge "
      "CPU | per client |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& r : rows) {
    const double ws50 = r.ws.value("p50_us", 0.0);
    const double ws99 = r.ws.value("p99_us", 0.0);
    const double raw50 = r.raw.value("p50_us", 0.0);
    const double raw99 = r.raw.value("p99_us", 0.0);
    std::printf("| %d | %.0f / %.0f | %.0f / %.0f | %.1f / %.1f | %d | %.2f %% | %.2f %% |\n", r.clients,
                ws50, ws99, raw50, raw99, raw50 > 0 ? ws50 / raw50 : 0.0, raw99 > 0 ? ws99 / raw99 : 0.0,
                r.ws.value("samples", 0), r.cpu_pct, (r.cpu_pct - idle_cpu_pct) / r.clients);
  }
  std::printf("\nbridge CPU with no client: %.2f %% (the per-client column subtracts it)\n", idle_cpu_pct);
}

/// A bridge serving `domain` with `extra` options, and the URL it printed; nullopt
/// when it did not start.
struct Bridge {
  std::unique_ptr<Process> process;
  std::string url;
};
std::optional<Bridge> StartBridge(const std::string& bin_dir, int domain,
                                  const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {bin_dir + "/rover-bridge",
                                   "--log-level",
                                   "warn",
                                   "live",
                                   "--domain",
                                   std::to_string(domain),
                                   "--port",
                                   "0",
                                   "--no-scene",
                                   "--progress-interval",
                                   "0",
                                   "--max-clients",
                                   "16"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  Bridge b{Process::Start(argv), ""};
  // The URL to open: with a token it carries it.
  const auto url = b.process ? rover::testing::WaitForLogMatch(
                                   *b.process, R"((wss?://127\.0\.0\.1:[0-9]+(/\?token=[0-9a-f]+)?))", 15s)
                             : std::nullopt;
  if (!url) return std::nullopt;
  b.url = *url;
  return b;
}

/// Publishes rt/rover/state at `rate_hz` until destroyed.
class StatePublisher {
 public:
  StatePublisher(int domain, double rate_hz) {
    participant_ = MakeParticipant(domain, "live-bench-publisher");
    if (!participant_) return;
    auto created =
        rover::dds::Writer<rover::msg::VehicleStatePubSubType>::Create(*participant_, rover::topics::kState);
    if (!created.ok()) return;
    writer_ = std::move(created).value();
    thread_ = std::thread([this, rate_hz] { Run(rate_hz); });
  }
  ~StatePublisher() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  StatePublisher(const StatePublisher&) = delete;
  StatePublisher& operator=(const StatePublisher&) = delete;
  [[nodiscard]] bool ok() const { return writer_ != nullptr; }

 private:
  void Run(double rate_hz) {
    rover::msg::VehicleState s;
    s.vehicle_id("bench");
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / rate_hz));
    auto next = std::chrono::steady_clock::now();
    std::uint64_t seq = 0;
    while (!stop_.load()) {
      s.seq(++seq);
      s.stamp_ns(rover::SystemClock::Instance().WallNs());
      writer_->Write(s);
      next += period;
      std::this_thread::sleep_until(next);
    }
  }

  std::unique_ptr<rover::dds::Participant> participant_;
  std::unique_ptr<rover::dds::Writer<rover::msg::VehicleStatePubSubType>> writer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct Args {
  std::string self;
  std::string bin_dir = "build/bin";
  std::string client_dir = "tests/interop/ws_client";
  double seconds = 10.0;
  double rate_hz = 50.0;
  bool access = false;
};

// 1 and 10 clients on a plain server, with the bridge's CPU per client.
int RunClients(const Args& a, int domain) {
  auto bridge = StartBridge(a.bin_dir, domain, {});
  if (!bridge) {
    std::fprintf(stderr, "live_bench: the bridge did not start\n");
    return 1;
  }
  const Setup setup{a.self, a.client_dir, bridge->url, domain, a.seconds, {}};
  double idle_cpu_pct = 0.0;
  {
    const double c0 = rover::bench::CpuSeconds(bridge->process->pid());
    std::this_thread::sleep_for(std::chrono::duration<double>(a.seconds));
    idle_cpu_pct = 100.0 * (rover::bench::CpuSeconds(bridge->process->pid()) - c0) / a.seconds;
  }
  std::vector<Row> rows;
  for (const int clients : {1, 10}) rows.push_back(MeasureClients(setup, *bridge->process, clients));
  bridge->process->Stop();
  PrintReport(rows, idle_cpu_pct, a.rate_hz, a.seconds);
  return 0;
}

// One client on a plain server, then on one with TLS, a token and a client
// certificate (mutual TLS): what client authentication costs per sample.
int RunAccess(const Args& a, int domain) {
  const std::string dir = "/tmp/live_bench_tls_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  if (!rover::testing::MakeTlsCa(dir, "ca") || !rover::testing::MakeTlsLeaf(dir, "server", "ca") ||
      !rover::testing::MakeTlsLeaf(dir, "client", "ca")) {
    std::fprintf(stderr, "live_bench: openssl could not make the certificates\n");
    return 1;
  }
  const std::vector<std::pair<std::string, std::vector<std::string>>> servers = {
      {"ws://, no authentication", {}},
      {"wss:// + token + client certificate",
       {"--tls-cert", dir + "/server.pem", "--tls-key", dir + "/server.key", "--tls-client-ca",
        dir + "/ca.pem", "--token-file", dir + "/token"}}};
  std::vector<Row> rows;
  for (const auto& [name, extra] : servers) {
    auto bridge = StartBridge(a.bin_dir, domain, extra);
    if (!bridge) {
      std::fprintf(stderr, "live_bench: the bridge (%s) did not start\n", name.c_str());
      return 1;
    }
    std::vector<std::string> identity;
    if (!extra.empty()) identity = {"--cert", dir + "/client.pem", "--key", dir + "/client.key"};
    const Setup setup{a.self, a.client_dir, bridge->url, domain, a.seconds, identity};
    rows.push_back(MeasureClients(setup, *bridge->process, 1));
    bridge->process->Stop();
  }
  std::filesystem::remove_all(dir);
  std::printf("### rover-bridge live, client authentication (VehicleState at %.0f Hz, %.0f s, 1 client)\n\n",
              a.rate_hz, a.seconds);
  std::printf(
      "| server | WebSocket p50 / p99 [us] | raw DDS p50 / p99 [us] | against ws:// p50 / p99 | bridge CPU "
      "|\n");
  std::printf("|---|---|---|---|---|\n");
  const double base50 = rows[0].ws.value("p50_us", 0.0), base99 = rows[0].ws.value("p99_us", 0.0);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    const double p50 = r.ws.value("p50_us", 0.0), p99 = r.ws.value("p99_us", 0.0);
    std::printf("| %s | %.0f / %.0f | %.0f / %.0f | %.2f / %.2f | %.2f %% |\n", servers[i].first.c_str(), p50,
                p99, r.raw.value("p50_us", 0.0), r.raw.value("p99_us", 0.0), base50 > 0 ? p50 / base50 : 0.0,
                base99 > 0 ? p99 / base99 : 0.0, r.cpu_pct);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"live_bench: rover-bridge live latency and CPU per client"};
  Args a;
  a.self = argv[0];
  app.add_option("--bin-dir", a.bin_dir);
  app.add_option("--client-dir", a.client_dir);
  app.add_option("--seconds", a.seconds)->check(CLI::Range(1.0, 600.0));
  app.add_option("--rate", a.rate_hz)->check(CLI::Range(1.0, 2000.0));
  app.add_flag("--access", a.access,
               "compare a plain server with one asking for TLS, a token and a client certificate");
  int reader_domain = 0;
  std::string reader_out;
  auto* reader = app.add_subcommand("reader", "raw DDS peer");
  reader->add_option("--domain", reader_domain)->required();
  reader->add_option("--seconds", a.seconds);
  reader->add_option("--out", reader_out)->required();
  CLI11_PARSE(app, argc, argv);
  rover::log::Init("live_bench", rover::log::Level::kWarn);
  if (*reader) return RunReader(reader_domain, a.seconds, reader_out);

  const int domain = rover::testing::FreshDomainId();
  StatePublisher publisher(domain, a.rate_hz);
  if (!publisher.ok()) return 1;
  std::this_thread::sleep_for(2s);  // discovery
  return a.access ? RunAccess(a, domain) : RunClients(a, domain);
}
