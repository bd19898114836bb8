#pragma once
// rover-operator's ways to run: the command loop with the dashboard, the one-shot
// --estop / --clear-estop, and --list.
#include <memory>
#include <optional>

#include "app_state.hpp"
#include "rover/dds/participant.hpp"
#include "rover/input/mission.hpp"

namespace rover::op::app {

/// The operator's participant, named after its operator_id, with the bulk flow
/// controller when `link.bulk_limit_kbit_s` > 0: every way to run makes it here.
[[nodiscard]] Result<std::unique_ptr<rover::dds::Participant>> CreateOperatorParticipant(
    const OperatorConfig& config, const Options& options);

/// The source in options.source published on rt/rover/cmd until it quits or
/// a signal arrives; returns the exit code.
[[nodiscard]] int Run(const OperatorConfig& config, const Options& options,
                      std::optional<rover::input::Mission> mission);

/// --estop / --clear-estop: one new sample, then wait until a reader (the
/// vehicle) matched and acknowledged it. Returns the exit code.
[[nodiscard]] int RunEstopOnce(const OperatorConfig& config, const Options& options, bool engage);

/// --list: listens for options.list_s, then prints one line per vehicle heard or
/// described (id, mode, link age, state rate, plant, course). 0, also when none is
/// heard (it says so on stderr); 1 on a DDS failure.
[[nodiscard]] int RunList(const OperatorConfig& config, const Options& options);

}  // namespace rover::op::app
