#pragma once
/// \file endpoints.hpp
/// Typed channel endpoints (STYLE.md rule 11): a task holds a writer or a reader handle for
/// each channel it uses — never the channel itself, never the whole channel set — so who
/// produces and who consumes a channel is a fact of the types that the wiring table hands out.
///
/// - QueueWriter / QueueReader: the producer and consumer side of an SpscQueue.
/// - MailboxWriter / MailboxReader: the writer and reader side of a Mailbox.
///
/// A handle is a non-owning view of a channel that outlives it (the stack owns both). Handles
/// move but do not copy, so each side has exactly one holder. A default-constructed handle is
/// not connected (`connected()` false): the wiring table leaves a port unconnected when the
/// mission needs no such data flow, and the task checks the port rather than a mode flag.
///
/// Threads: a writer's methods from the producer's thread, a reader's from the consumer's
/// thread (the channel's own contract, spsc_queue.hpp / mailbox.hpp); `connected()` and the
/// counters from any thread.

#include <cstddef>
#include <cstdint>
#include <utility>

#include "aerobat/middleware/mailbox.hpp"
#include "aerobat/middleware/spsc_queue.hpp"

namespace aerobat::middleware {

namespace detail {
/// A move-only, non-owning pointer to a channel.
template <typename C>
class Endpoint {
 public:
  Endpoint() noexcept = default;
  explicit Endpoint(C& channel) noexcept : ch_(&channel) {}
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;
  Endpoint(Endpoint&& other) noexcept : ch_(std::exchange(other.ch_, nullptr)) {}
  Endpoint& operator=(Endpoint&& other) noexcept {
    ch_ = std::exchange(other.ch_, nullptr);
    return *this;
  }
  ~Endpoint() = default;

  /// Any thread.
  [[nodiscard]] bool connected() const noexcept { return ch_ != nullptr; }

 protected:
  C* ch_ = nullptr;
};
}  // namespace detail

/// Producer side of an SpscQueue<T, N>.
template <typename T, std::size_t N>
class QueueWriter : public detail::Endpoint<SpscQueue<T, N>> {
  using Base = detail::Endpoint<SpscQueue<T, N>>;

 public:
  using Base::Base;
  /// Producer thread. False when the queue is full (the queue counts the rejection).
  [[nodiscard]] bool tryPush(const T& value) noexcept(noexcept(std::declval<SpscQueue<T, N>&>().tryPush(value))) {
    return this->ch_->tryPush(value);
  }
  /// Producer thread.
  [[nodiscard]] bool tryPush(T&& value) noexcept(noexcept(std::declval<SpscQueue<T, N>&>().tryPush(std::move(value)))) {
    return this->ch_->tryPush(std::move(value));
  }
  /// Any thread: pushes rejected because the queue was full.
  [[nodiscard]] std::uint64_t rejectedPushes() const noexcept { return this->ch_->rejectedPushes(); }
};

/// Consumer side of an SpscQueue<T, N>.
template <typename T, std::size_t N>
class QueueReader : public detail::Endpoint<SpscQueue<T, N>> {
  using Base = detail::Endpoint<SpscQueue<T, N>>;

 public:
  using Base::Base;
  /// Consumer thread. The oldest element, or null when empty (or not connected).
  [[nodiscard]] T* front() noexcept { return this->ch_ ? this->ch_->front() : nullptr; }
  /// Consumer thread. Drops the element front() returned.
  void pop() noexcept { this->ch_->pop(); }
  /// Consumer thread. Drops every queued element.
  void drain() noexcept {
    while (front() != nullptr) pop();
  }
  /// Any thread: pushes the producer could not make because the queue was full.
  [[nodiscard]] std::uint64_t rejectedPushes() const noexcept { return this->ch_ ? this->ch_->rejectedPushes() : 0; }
};

/// Writer side of a Mailbox<T>.
template <typename T>
class MailboxWriter : public detail::Endpoint<Mailbox<T>> {
  using Base = detail::Endpoint<Mailbox<T>>;

 public:
  using Base::Base;
  /// Writer thread.
  void write(const T& value) noexcept(noexcept(std::declval<Mailbox<T>&>().write(value))) { this->ch_->write(value); }
  /// Writer thread.
  void write(T&& value) noexcept(noexcept(std::declval<Mailbox<T>&>().write(std::move(value)))) {
    this->ch_->write(std::move(value));
  }
};

/// Reader side of a Mailbox<T>.
template <typename T>
class MailboxReader : public detail::Endpoint<Mailbox<T>> {
  using Base = detail::Endpoint<Mailbox<T>>;

 public:
  using Base::Base;
  /// Reader thread (mailbox.hpp: read()).
  [[nodiscard]] MailboxRead<T> read() noexcept { return this->ch_->read(); }
  /// Reader thread (mailbox.hpp: tryRead()).
  [[nodiscard]] bool tryRead(T& out) noexcept(noexcept(std::declval<Mailbox<T>&>().tryRead(out))) {
    return this->ch_->tryRead(out);
  }
};

}  // namespace aerobat::middleware
