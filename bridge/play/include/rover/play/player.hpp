#pragma once
// MCAP -> DDS playback: every recorded channel (that the filter accepts) gets a
// dds::RawWriter (the recorded CDR bytes go out as they are) with the recorded type
// name, key kind and QoS (channel metadata written by the recorder), and messages are
// published in log_time order with their recorded spacing, scaled by the rate.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rover/dds/participant.hpp"
#include "rover/mcap/status.hpp"
#include "rover/record/topic_filter.hpp"

namespace rover::play {

struct PlayerOptions {
  std::string input_path;
  record::TopicFilter filter;
  /// Speed factor: 2 = twice as fast (spacing halved). Must be > 0.
  double rate = 1.0;
  /// [s] skip the first part of the recording (from its first message).
  double start_offset_s = 0.0;
  bool loop = false;
  /// Before the first message, wait until every writer has this many matched readers.
  int wait_subscribers = 0;
  double wait_timeout_s = 10.0;
  /// Play a file without a valid summary (unfinished recording) instead of refusing.
  bool allow_incomplete = false;
  /// Which DDS topics this participant may publish (its enclave's grant); empty =
  /// every topic. A channel on any other topic is left out with a warning.
  std::function<bool(const std::string&)> may_publish;
};

struct PlayerStats {
  std::uint64_t published = 0;
  std::uint64_t failed = 0;  ///< writes Fast DDS refused
  std::uint64_t loops = 0;   ///< completed passes
  std::uint64_t skipped_chunks = 0;
  double elapsed_s = 0.0;
};

struct PlayedTopic {
  std::string topic;
  std::string type_name;
  std::string reliability;
  std::string durability;
  bool keyed = false;
  bool exact_keys = false;  ///< key from the contract's generated type (else a payload hash)
};

class Player {
 public:
  /// Opens the file and creates the writers. The reason there is no player: the
  /// reader's code for a missing or corrupt file ("cannot read <path>: ..."), kTruncated
  /// for an unfinished file (without allow_incomplete), kParseError for a channel's bad
  /// QoS metadata, kInvalidArgument for a bad rate or when no channel is selected,
  /// kInternal when Fast DDS refuses a topic or writer.
  [[nodiscard]] static Result<std::unique_ptr<Player>> Create(dds::Participant& participant,
                                                              const PlayerOptions& options);
  ~Player();
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  [[nodiscard]] const std::vector<PlayedTopic>& topics() const;
  /// [s] log time span of the selected part of the file.
  [[nodiscard]] double duration_s() const;

  /// Plays until done (or, with loop, until stop). Progress is called about once a
  /// second from this thread. Returns a failed Status on a read error.
  using Progress = std::function<void(const PlayerStats&)>;
  [[nodiscard]] mcap::Status Run(const std::atomic<bool>& stop, const Progress& progress = {});
  [[nodiscard]] PlayerStats stats() const;

  struct Impl;

 private:
  explicit Player(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace rover::play
