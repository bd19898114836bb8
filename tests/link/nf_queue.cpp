#include "nf_queue.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstring>

namespace rover::link {
namespace {

// Packets the kernel holds for this queue before it drops new ones: far above what a
// radio has in flight (500 kbit/s for 180 ms is about 100 small packets).
constexpr std::uint32_t kQueueMaxLen = 8192;
// The socket's receive buffer: a burst of metadata-only messages (about 100 bytes each).
constexpr unsigned int kReceiveBufferBytes = 4u << 20;

Status Unavailable(const std::string& what) {
  return {StatusCode::kUnavailable, fmt::format("NFQUEUE unavailable: {}: {}", what, std::strerror(errno))};
}

}  // namespace

Result<std::unique_ptr<NfQueue>> NfQueue::Open(std::uint16_t num, OnPacket on_packet) {
  std::unique_ptr<NfQueue> q(new NfQueue());
  q->on_packet_ = std::move(on_packet);
  q->handle_ = nfq_open();
  if (q->handle_ == nullptr) return Unavailable("nfq_open");
  q->queue_ = nfq_create_queue(q->handle_, num, &NfQueue::Callback, q.get());
  if (q->queue_ == nullptr) {
    return Unavailable(fmt::format("queue {} (taken by another process? --queue-num picks another)", num));
  }
  if (nfq_set_mode(q->queue_, NFQNL_COPY_META, 0) < 0) return Unavailable("copy mode");
  if (nfq_set_queue_maxlen(q->queue_, kQueueMaxLen) < 0) return Unavailable("queue length");
  // Best effort: without it the default buffer only overflows sooner, and that is counted.
  (void)nfnl_rcvbufsiz(nfq_nfnlh(q->handle_), kReceiveBufferBytes);
  q->fd_ = nfq_fd(q->handle_);
  const int flags = ::fcntl(q->fd_, F_GETFL);
  if (flags < 0 || ::fcntl(q->fd_, F_SETFL, flags | O_NONBLOCK) < 0)
    return Unavailable("non-blocking socket");
  return q;
}

NfQueue::~NfQueue() {
  if (queue_ != nullptr) nfq_destroy_queue(queue_);
  if (handle_ != nullptr) nfq_close(handle_);
}

int NfQueue::Callback(nfq_q_handle* /*queue*/, nfgenmsg* /*message*/, nfq_data* data, void* self) {
  const nfqnl_msg_packet_hdr* header = nfq_get_msg_packet_hdr(data);
  if (header != nullptr) static_cast<NfQueue*>(self)->on_packet_(ntohl(header->packet_id));
  return 0;
}

Status NfQueue::Drain(int max_messages) {
  alignas(nlmsghdr) char buf[8192];
  for (int i = 0; i < max_messages; ++i) {
    const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return Status::Ok();
      if (errno == EINTR) continue;
      if (errno == ENOBUFS) {
        ++overflows_;
        continue;
      }
      return {StatusCode::kIoError, fmt::format("NFQUEUE read: {}", std::strerror(errno))};
    }
    nfq_handle_packet(handle_, buf, static_cast<int>(n));
  }
  return Status::Ok();
}

Status NfQueue::Verdict(std::uint32_t id, bool accept) {
  if (nfq_set_verdict(queue_, id, accept ? NF_ACCEPT : NF_DROP, 0, nullptr) < 0) {
    return {StatusCode::kIoError, fmt::format("NFQUEUE verdict for packet {}: {}", id, std::strerror(errno))};
  }
  return Status::Ok();
}

}  // namespace rover::link
