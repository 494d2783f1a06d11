#pragma once
/// \file spsc_queue.hpp
/// Bounded single-producer / single-consumer ring buffer, lock-free and wait-free
/// (rigtorp/SPSCQueue layout, DESIGN.md §4): the stream channel for IMU samples, frames and
/// scans, which must never drop silently. A full queue rejects the push and counts it; it
/// never blocks and never allocates after construction.
///
/// Threads: exactly one producer thread (tryPush, tryEmplace) and one consumer thread
/// (tryPop, front, pop) at a time. Either role may move to another thread only across a
/// happens-before edge (thread start/join, a mutex), e.g. the main thread draining a queue
/// after the executor joined its threads. sizeApprox(), capacity() and rejectedPushes() may
/// be called from any thread.

#include <atomic>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <optional>
#include <type_traits>
#include <utility>

namespace aerobat::middleware {

/// Distance that keeps data written by different threads from interfering. 128, not 64:
/// x86-64 (and many ARMv8) L2 prefetchers pull cache lines in adjacent pairs, so two hot
/// indices 64 bytes apart still bounce together (folly uses 128 for the same reason). A
/// fixed value rather than std::hardware_destructive_interference_size, which GCC warns may
/// change between compiler versions (an ABI hazard for a header type).
inline constexpr std::size_t kInterferenceBytes = 128;

/// Bounded lock-free SPSC queue of `N` elements of `T` (N a power of two).
template <typename T, std::size_t N>
class SpscQueue {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "SpscQueue capacity must be a power of two >= 2");
  static_assert(std::atomic<std::size_t>::is_always_lock_free, "index atomics must be lock-free");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "counter atomics must be lock-free");
  static_assert(std::is_nothrow_destructible_v<T>, "elements are destroyed on the noexcept pop path");

 public:
  using value_type = T;

  SpscQueue() : slots_(allocateSlots()) {}
  /// Destroys the elements still queued. No other thread may use the queue any more.
  ~SpscQueue() {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    for (std::size_t i = head_.load(std::memory_order_relaxed); i != tail; ++i) {
      slot(i)->~T();
    }
    ::operator delete (static_cast<void*>(slots_ - kPadSlots), std::align_val_t{kSlotAlign});
  }
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;
  SpscQueue(SpscQueue&&) = delete;
  SpscQueue& operator=(SpscQueue&&) = delete;

  /// Producer thread. Copies `value` in; false (and counted) when full.
  [[nodiscard]] bool tryPush(const T& value) noexcept(std::is_nothrow_copy_constructible_v<T>) {
    return tryEmplace(value);
  }
  /// Producer thread. Moves `value` in when there is room; false (and counted) when full,
  /// in which case `value` is left untouched.
  [[nodiscard]] bool tryPush(T&& value) noexcept(std::is_nothrow_move_constructible_v<T>) {
    return tryEmplace(std::move(value));
  }
  /// Producer thread. Constructs an element in place; false (and counted) when full. If the
  /// constructor throws, the queue is unchanged.
  template <typename... Args>
  [[nodiscard]] bool tryEmplace(Args&&... args) noexcept(std::is_nothrow_constructible_v<T, Args&&...>) {
    static_assert(std::is_constructible_v<T, Args&&...>, "T is not constructible from these arguments");
    // Only this thread writes tail_, so a relaxed load reads our own last store.
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_cache_ == N) {
      // Looks full with the cached head: refresh it. Acquire pairs with the consumer's
      // release in pop(), so the slot it freed is fully destroyed before we reuse it.
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail - head_cache_ == N) {
        // Only the producer writes the counter: a plain increment, no locked instruction.
        rejected_.store(rejected_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    ::new (static_cast<void*>(slot(tail))) T(std::forward<Args>(args)...);
    // Release publishes the constructed element to the consumer's acquire in front().
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Consumer thread. The oldest element, or nullptr when empty. The pointer stays valid
  /// until pop().
  [[nodiscard]] T* front() noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      // Acquire pairs with the producer's release in tryEmplace(): the element is visible.
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return nullptr;
    }
    return slot(head);
  }

  /// Consumer thread. Destroys the oldest element. Precondition: front() != nullptr.
  void pop() noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    assert(head != tail_.load(std::memory_order_acquire) && "pop() on an empty SpscQueue");
    slot(head)->~T();
    // Release hands the destroyed slot back to the producer's acquire in tryEmplace().
    head_.store(head + 1, std::memory_order_release);
  }

  /// Consumer thread. Moves the oldest element out, or std::nullopt when empty.
  [[nodiscard]] std::optional<T> tryPop() noexcept(std::is_nothrow_move_constructible_v<T>) {
    T* const p = front();
    if (p == nullptr) return std::nullopt;
    std::optional<T> out(std::move(*p));
    pop();
    return out;
  }

  /// Any thread. Number of queued elements; exact only when neither side is active.
  [[nodiscard]] std::size_t sizeApprox() const noexcept {
    // Head first: tail read afterwards is >= that head, so the difference is never negative;
    // it can exceed N if the consumer advanced meanwhile, hence the clamp.
    const std::size_t head = head_.load(std::memory_order_acquire);
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    const std::size_t size = tail - head;
    return size > N ? N : size;
  }
  /// Any thread. True when sizeApprox() == 0.
  [[nodiscard]] bool emptyApprox() const noexcept { return sizeApprox() == 0; }
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return N; }
  /// Any thread. Pushes rejected because the queue was full, since construction (monotonic).
  [[nodiscard]] std::uint64_t rejectedPushes() const noexcept {
    return rejected_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::size_t kMask = N - 1;
  static constexpr std::size_t kSlotAlign = alignof(T) > kInterferenceBytes ? alignof(T) : kInterferenceBytes;
  // Padding slots before and after the ring keep neighbouring heap data off the first and
  // last slots' cache lines.
  static constexpr std::size_t kPadSlots = (kInterferenceBytes + sizeof(T) - 1) / sizeof(T);

  static T* allocateSlots() {
    void* raw = ::operator new (sizeof(T) * (N + 2 * kPadSlots), std::align_val_t{kSlotAlign});
    return static_cast<T*>(raw) + kPadSlots;
  }
  [[nodiscard]] T* slot(std::size_t index) const noexcept { return slots_ + (index & kMask); }

  // Read-mostly by both sides.
  alignas(kInterferenceBytes) T* const slots_;
  // Consumer-owned line: its index (read by the producer) and its cache of the producer's.
  alignas(kInterferenceBytes) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;
  // Producer-owned line.
  alignas(kInterferenceBytes) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;
  // Written only on the (rare) full path; kept off the producer's hot line.
  // The class's alignment (kInterferenceBytes) rounds its size up, so this line is not shared either.
  alignas(kInterferenceBytes) std::atomic<std::uint64_t> rejected_{0};
};

}  // namespace aerobat::middleware
