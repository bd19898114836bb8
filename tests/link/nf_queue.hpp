#pragma once
// One NFQUEUE queue read with libnetfilter_queue: packet ids in, verdicts out, in any
// order. Only the packets' metadata is copied to userspace (the emulator needs their
// ids, not their bytes). Closing the queue drops what is still queued in the kernel.
#include <cstdint>
#include <functional>
#include <memory>

#include "rover/common/status.hpp"

struct nfq_handle;
struct nfq_q_handle;
struct nfgenmsg;
struct nfq_data;

namespace rover::link {

class NfQueue {
 public:
  using OnPacket = std::function<void(std::uint32_t id)>;

  /// Binds queue `num` in this network namespace; kUnavailable (the message starting
  /// "NFQUEUE unavailable: ") when the kernel refuses, e.g. another process holds it.
  [[nodiscard]] static Result<std::unique_ptr<NfQueue>> Open(std::uint16_t num, OnPacket on_packet);
  ~NfQueue();
  NfQueue(const NfQueue&) = delete;
  NfQueue& operator=(const NfQueue&) = delete;

  /// The socket to poll for input.
  [[nodiscard]] int fd() const { return fd_; }
  /// Reads what is ready without blocking (at most `max_messages`), calling on_packet for
  /// each packet. An error other than the kernel having dropped messages is returned.
  [[nodiscard]] Status Drain(int max_messages);
  /// Lets the packet go on (accept) or drops it.
  [[nodiscard]] Status Verdict(std::uint32_t id, bool accept);
  /// Messages the kernel could not hand over (the socket's buffer full): their packets
  /// were dropped in the kernel.
  [[nodiscard]] std::uint64_t overflows() const { return overflows_; }

 private:
  NfQueue() = default;
  static int Callback(nfq_q_handle* queue, nfgenmsg* message, nfq_data* data, void* self);

  nfq_handle* handle_ = nullptr;
  nfq_q_handle* queue_ = nullptr;
  int fd_ = -1;
  OnPacket on_packet_;
  std::uint64_t overflows_ = 0;
};

}  // namespace rover::link
