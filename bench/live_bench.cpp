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
//   live_bench reader --domain N --seconds S --out FILE   (the raw DDS peer)
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "harness.hpp"
#include "process.hpp"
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
};

/// `clients` Node clients through the bridge next to one raw DDS peer, for
/// setup.seconds; the bridge's CPU is measured after their warm-up.
Row MeasureClients(const Setup& setup, const Process& bridge, int clients) {
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(clients);
  const std::string ws_out = "/tmp/live_bench_ws_" + tag + ".json";
  const std::string raw_out = "/tmp/live_bench_raw_" + tag + ".json";
  auto raw = Process::Start({setup.self, "reader", "--domain", std::to_string(setup.domain), "--seconds",
                             std::to_string(setup.seconds), "--out", raw_out});
  auto node = Process::Start({"/usr/bin/env", "node", setup.client_dir + "/ws_client.mjs", "--url", setup.url,
                              "--mode", "bench", "--connections", std::to_string(clients), "--seconds",
                              std::to_string(setup.seconds), "--out", ws_out});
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"live_bench: rover-bridge live latency and CPU per client"};
  std::string bin_dir = "build/bin";
  std::string client_dir = "tests/interop/ws_client";
  double seconds = 10.0;
  double rate_hz = 50.0;
  app.add_option("--bin-dir", bin_dir);
  app.add_option("--client-dir", client_dir);
  app.add_option("--seconds", seconds)->check(CLI::Range(1.0, 600.0));
  app.add_option("--rate", rate_hz)->check(CLI::Range(1.0, 2000.0));
  int reader_domain = 0;
  std::string reader_out;
  auto* reader = app.add_subcommand("reader", "raw DDS peer");
  reader->add_option("--domain", reader_domain)->required();
  reader->add_option("--seconds", seconds);
  reader->add_option("--out", reader_out)->required();
  CLI11_PARSE(app, argc, argv);
  rover::log::Init("live_bench", rover::log::Level::kWarn);
  if (*reader) return RunReader(reader_domain, seconds, reader_out);

  const int domain = rover::testing::FreshDomainId();
  auto bridge = Process::Start({bin_dir + "/rover-bridge", "--log-level", "warn", "live", "--domain",
                                std::to_string(domain), "--port", "0", "--no-scene", "--progress-interval",
                                "0", "--max-clients", "16"});
  const auto url =
      bridge ? rover::testing::WaitForLogMatch(*bridge, R"((ws://127\.0\.0\.1:[0-9]+))", 15s) : std::nullopt;
  if (!url) {
    std::fprintf(stderr, "live_bench: the bridge did not start\n");
    return 1;
  }
  auto participant = MakeParticipant(domain, "live-bench-publisher");
  if (!participant) return 1;
  auto writer_created =
      rover::dds::Writer<rover::msg::VehicleStatePubSubType>::Create(*participant, rover::topics::kState);
  if (!writer_created.ok()) return 1;
  auto writer = std::move(writer_created).value();
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    rover::msg::VehicleState s;
    s.vehicle_id("bench");
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / rate_hz));
    auto next = std::chrono::steady_clock::now();
    std::uint64_t seq = 0;
    while (!stop.load()) {
      s.seq(++seq);
      s.stamp_ns(rover::SystemClock::Instance().WallNs());
      writer->Write(s);
      next += period;
      std::this_thread::sleep_until(next);
    }
  });
  std::this_thread::sleep_for(2s);  // discovery

  const Setup setup{argv[0], client_dir, *url, domain, seconds};
  double idle_cpu_pct = 0.0;
  {
    const double c0 = rover::bench::CpuSeconds(bridge->pid());
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    idle_cpu_pct = 100.0 * (rover::bench::CpuSeconds(bridge->pid()) - c0) / seconds;
  }
  std::vector<Row> rows;
  for (const int clients : {1, 10}) rows.push_back(MeasureClients(setup, *bridge, clients));
  stop.store(true);
  publisher.join();
  bridge->Stop();

  PrintReport(rows, idle_cpu_pct, rate_hz, seconds);
  return 0;
}
