// A fixed-capacity single-producer single-consumer queue with FreeRTOS queue semantics
// for a zero timeout: send fails when full, receive fails when empty, nothing blocks.
// Lock-free: the producer writes only head_, the consumer only tail_, so the balance
// task never waits on the navigation task.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>

namespace magnav::fw {

template <class T, std::size_t Capacity>
class SpscQueue {
  static_assert(Capacity >= 1, "a queue holds at least one item");

 public:
  // Producer side. False (and nothing written) when the queue is full.
  bool send(const T& item) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = (head + 1) % kSlots;
    if (next == tail_.load(std::memory_order_acquire)) return false;
    slots_[head] = item;
    head_.store(next, std::memory_order_release);
    return true;
  }

  // Consumer side. False (and `out` untouched) when the queue is empty.
  bool receive(T& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail];
    tail_.store((tail + 1) % kSlots, std::memory_order_release);
    return true;
  }

  std::size_t size() const {
    const std::size_t h = head_.load(std::memory_order_acquire), t = tail_.load(std::memory_order_acquire);
    return (h + kSlots - t) % kSlots;
  }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  static constexpr std::size_t kSlots = Capacity + 1;  // one slot kept empty: full != empty
  std::array<T, kSlots> slots_{};
  std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> tail_{0};
};

}  // namespace magnav::fw
