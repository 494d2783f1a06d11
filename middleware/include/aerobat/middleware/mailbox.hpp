#pragma once
/// \file mailbox.hpp
/// Latest-value channel (DESIGN.md §4) for state, trajectory, command and the map snapshot:
/// one writer thread, one reader thread, lock-free and wait-free for any copyable T.
///
/// Triple buffer: the writer owns a back slot, the reader a front slot, and the third
/// ("middle") slot index lives in one atomic word with a "fresh" bit. write() fills the back
/// slot and exchanges it with the middle, marking it fresh; read() exchanges the front slot
/// with the middle only when the middle is fresh. Neither side ever waits for the other, and
/// the reader always sees a whole value (never a mix of two writes).
///
/// Each write carries a generation number (1, 2, ...), so the reader knows whether a value
/// is new and how many writes it never saw: missed = gen_now - gen_last_read - 1.
///
/// Old values are overwritten by the writer's assignment into its back slot, so releasing a
/// large value (e.g. the last reference to a MapSnapshot) happens on the writer's thread,
/// never on the reader's.
///
/// Threads: write() from one writer thread, read()/tryRead()/lastReadGeneration() from one
/// reader thread (roles may move to another thread across a happens-before edge, e.g. a
/// join); peekGeneration() from any thread.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "aerobat/middleware/spsc_queue.hpp"  // kInterferenceBytes

namespace aerobat::middleware {

/// What the reader got from Mailbox::read().
template <typename T>
struct MailboxRead {
  const T& value;                ///< the latest value read (default T before any write)
  std::uint64_t generation = 0;  ///< its generation (0: nothing written yet)
  std::uint64_t missed = 0;      ///< writes overwritten before this reader saw them
  bool fresh = false;            ///< true if `value` is newer than the previous read
};

/// Latest-value, single-writer / single-reader, lock-free channel.
template <typename T>
class Mailbox {
  static_assert(std::is_default_constructible_v<T>, "Mailbox slots start default-constructed");
  static_assert(std::is_copy_assignable_v<T>, "Mailbox copies values into its slots");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "the slot exchange must be lock-free");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the generation must be lock-free");

 public:
  Mailbox() = default;
  /// Starts with `initial` in every slot (still generation 0: "nothing written").
  explicit Mailbox(const T& initial) {
    for (auto& s : slots_) s.value = initial;
  }
  Mailbox(const Mailbox&) = delete;
  Mailbox& operator=(const Mailbox&) = delete;
  Mailbox(Mailbox&&) = delete;
  Mailbox& operator=(Mailbox&&) = delete;

  /// Writer thread. Publishes a copy of `value` as the latest.
  void write(const T& value) noexcept(std::is_nothrow_copy_assignable_v<T>) {
    slots_[back_].value = value;
    publish();
  }
  /// Writer thread. Publishes `value` (moved) as the latest.
  void write(T&& value) noexcept(std::is_nothrow_move_assignable_v<T>) {
    slots_[back_].value = std::move(value);
    publish();
  }

  /// Reader thread. Takes the latest value if it is newer than the last read; the returned
  /// reference is valid until this reader's next read()/tryRead().
  [[nodiscard]] MailboxRead<T> read() noexcept {
    bool fresh = false;
    std::uint64_t missed = 0;
    // Relaxed is enough for the test: the exchange below is what synchronises.
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
      // Acquire: see the writer's slot contents. Release: hand our old front slot back only
      // after we finished reading it.
      front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndexMask;
      const std::uint64_t gen = slots_[front_].generation;
      missed = gen - last_read_gen_ - 1;
      last_read_gen_ = gen;
      fresh = true;
    }
    return MailboxRead<T>{slots_[front_].value, last_read_gen_, missed, fresh};
  }

  /// Reader thread. Copies the latest value into `out` and returns true when it is newer
  /// than the last read; leaves `out` untouched and returns false otherwise.
  [[nodiscard]] bool tryRead(T& out) noexcept(std::is_nothrow_copy_assignable_v<T>) {
    const MailboxRead<T> r = read();
    if (r.fresh) out = r.value;
    return r.fresh;
  }

  /// Reader thread. Generation of the value the reader holds (0 before the first read).
  [[nodiscard]] std::uint64_t lastReadGeneration() const noexcept { return last_read_gen_; }

  /// Any thread. Number of writes published so far (the latest generation).
  [[nodiscard]] std::uint64_t peekGeneration() const noexcept {
    return published_gen_.load(std::memory_order_acquire);
  }

 private:
  static constexpr std::uint32_t kIndexMask = 0x3U;
  static constexpr std::uint32_t kFresh = 0x4U;

  void publish() noexcept {
    Slot& s = slots_[back_];
    s.generation = ++write_gen_;
    // Release publishes the slot; acquire makes the slot we get back (the reader's former
    // front) safe to overwrite.
    back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndexMask;
    published_gen_.store(write_gen_, std::memory_order_release);
  }

  struct alignas(kInterferenceBytes) Slot {
    T value{};
    std::uint64_t generation = 0;
  };

  Slot slots_[3];
  // Shared word: index of the middle slot | kFresh.
  alignas(kInterferenceBytes) std::atomic<std::uint32_t> middle_{1};
  std::atomic<std::uint64_t> published_gen_{0};
  // Writer-owned.
  alignas(kInterferenceBytes) std::uint32_t back_ = 0;
  std::uint64_t write_gen_ = 0;
  // Reader-owned.
  alignas(kInterferenceBytes) std::uint32_t front_ = 2;
  std::uint64_t last_read_gen_ = 0;
};

}  // namespace aerobat::middleware
