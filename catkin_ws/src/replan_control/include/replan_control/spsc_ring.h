/// @file
/// A bounded single-producer single-consumer ring: wait-free push and pop, no allocation after construction.
/// The hand-over primitive between the 200 Hz loop and the ROS threads.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>

namespace replan {
namespace control {

/// Capacity N - 1 usable slots (one slot separates full from empty). T must be copy-assignable.
template <typename T, size_t N>
class SpscRing {
  static_assert(N >= 2, "SpscRing needs at least two slots");

 public:
  /// Producer side. Real-time safe. Returns false (and drops `value`) when full.
  bool push(const T& value) {
    const size_t head = head_.load(std::memory_order_relaxed);
    const size_t next = (head + 1) % N;
    if (next == tail_.load(std::memory_order_acquire)) return false;
    slots_[head] = value;
    head_.store(next, std::memory_order_release);
    return true;
  }
  /// Consumer side. Real-time safe. Returns false when empty.
  bool pop(T* value) {
    const size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    *value = slots_[tail];
    tail_.store((tail + 1) % N, std::memory_order_release);
    return true;
  }
  /// Producer side: true when a push would fail. Stays false until the producer pushes.
  bool full() const { return (head_.load(std::memory_order_relaxed) + 1) % N == tail_.load(std::memory_order_acquire); }
  bool empty() const { return tail_.load(std::memory_order_acquire) == head_.load(std::memory_order_acquire); }
  static constexpr size_t capacity() { return N - 1; }

 private:
  std::array<T, N> slots_{};
  alignas(64) std::atomic<size_t> head_{0};
  alignas(64) std::atomic<size_t> tail_{0};
};

}  // namespace control
}  // namespace replan
