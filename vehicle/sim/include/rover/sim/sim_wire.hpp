#pragma once
// The simulator's own topics on the wire (target rover::sim_wire): its ground truth as
// rt/rover/sim/truth (msg::SimTruth) and its course as rt/rover/sim/terrain
// (msg::TerrainProfile). Plain conversions, for rover-sim and the vehicle's in-process
// simulator alike.
#include <cstdint>
#include <string>

#include "rover/sim/simulator.hpp"
#include "rover/sim/terrain.hpp"
#include "rover_msgs.h"

namespace rover::sim {

/// `truth` as rt/rover/sim/truth. stamp_ns and seq are those of the sensor frame the
/// truth belongs to (its sample time on the drivers' clock and its seq as published on
/// rt/rover/sensors), so that a reader joins truth and frame, or truth and a
/// VehicleState's sensor_seq, on seq. Pods go from the simulator's [central, front,
/// rear] to the wire's [front, central, rear]; slip from the simulator's "axle minus
/// wheels" to the wire's "wheels minus axle" (as VehicleState.pod_slip_mps).
void ToWire(const GroundTruth& truth, const std::string& vehicle_id, int64_t stamp_ns, uint64_t seq,
            msg::SimTruth* out);

/// The left track's profile of `course` as rt/rover/sim/terrain, in the simulator's W:
/// x relative to the body's start on the course (start_x_m; NaN = the course's own
/// start, as SimOptions::start_x_m), z as the course has it. `course_label` names the
/// course as the user gave it (built-in name or terrain file).
void ToWire(const TerrainCourse& course, double start_x_m, const std::string& course_label,
            const std::string& vehicle_id, int64_t stamp_ns, msg::TerrainProfile* out);

}  // namespace rover::sim
