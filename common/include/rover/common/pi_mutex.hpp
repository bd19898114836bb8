#pragma once
// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT), usable with
// std::lock_guard / std::unique_lock.
//
// Why: the vehicle's control loop may run on SCHED_FIFO while DDS listener threads,
// at normal priority, take the same lock for a few microseconds to hand over a
// command. With a plain mutex a listener preempted while holding it (another process
// on that core) blocks the real-time loop for as long as it stays preempted, so each
// such preemption shows as a late period (docs/BENCHMARKS.md "Loop timing"). With
// inheritance the holder runs at the waiter's priority until it unlocks.
#include <pthread.h>

#include <system_error>

namespace rover {

class PiMutex {
 public:
  PiMutex() {
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT);
    const int rc = pthread_mutex_init(&m_, &attr);
    pthread_mutexattr_destroy(&attr);
    if (rc != 0) throw std::system_error(rc, std::generic_category(), "pthread_mutex_init");
  }
  ~PiMutex() { pthread_mutex_destroy(&m_); }
  PiMutex(const PiMutex&) = delete;
  PiMutex& operator=(const PiMutex&) = delete;

  void lock() {
    const int rc = pthread_mutex_lock(&m_);
    if (rc != 0) throw std::system_error(rc, std::generic_category(), "pthread_mutex_lock");
  }
  bool try_lock() { return pthread_mutex_trylock(&m_) == 0; }
  void unlock() { pthread_mutex_unlock(&m_); }

 private:
  pthread_mutex_t m_;
};

}  // namespace rover
