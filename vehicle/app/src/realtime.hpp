#pragma once
// The loop thread's real-time configuration (docs/CONTROL.md "Real-time options").
#include "rover/vehicle/config.hpp"

namespace rover::vehicle {

/// For the calling thread only: 1 ns timer slack, CPU pinning (`loop_cpu`), and
/// SCHED_FIFO at `realtime_priority` with locked memory. Threads inherit scheduling
/// and affinity from their creator, so call it after every other thread exists (the
/// DDS threads, the state publisher's). What the system refuses is a warning: the
/// vehicle then runs with normal scheduling.
void ConfigureRealtimeLoopThread(const VehicleConfig& config);

}  // namespace rover::vehicle
