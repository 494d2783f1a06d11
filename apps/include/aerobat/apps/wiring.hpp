#pragma once
/// \file wiring.hpp
/// The record of a stack's wiring: which task produces and which consumes each channel, and
/// each task's timing. The wiring table (stack.cpp) asks it for every endpoint it hands to a
/// task, so what `aerobat run --print-wiring` prints is what the stack was built with — not a
/// second description that could drift from it.
///
/// It also enforces the channels' contract: one producer and one consumer per channel (both
/// SpscQueue and Mailbox are single-writer / single-reader); a second one throws
/// std::logic_error while the stack is being built, before any thread starts.
///
/// Threads: the main thread, while building the stack.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "aerobat/middleware/endpoints.hpp"
#include "aerobat/middleware/task_config.hpp"

namespace aerobat::apps {

/// A channel's name and the message type it carries (as printed).
struct ChannelId {
  const char* name;
  const char* type;
};

/// A named SpscQueue<T, N>: a stream that must not drop silently (DESIGN.md §4).
template <typename T, std::size_t N>
struct QueueChannel {
  explicit QueueChannel(ChannelId channel_id) noexcept : id(channel_id) {}
  ChannelId id;
  middleware::SpscQueue<T, N> q;
};

/// A named Mailbox<T>: the latest value.
template <typename T>
struct MailboxChannel {
  explicit MailboxChannel(ChannelId channel_id) noexcept : id(channel_id) {}
  ChannelId id;
  middleware::Mailbox<T> box;
};

class Wiring {
 public:
  struct ChannelInfo {
    std::string name, type, kind;  ///< kind: queue | mailbox
    std::size_t capacity = 0;      ///< queue slots (0 for a mailbox)
    std::string producer;
    std::vector<std::string> consumers;
  };
  struct TaskInfo {
    middleware::TaskConfig config;
    std::vector<std::string> in, out;  ///< channel names, in the order the table connects them
  };

  /// Declare a task (in the table's order) before connecting its endpoints.
  void task(const middleware::TaskConfig& config);

  template <typename T, std::size_t N>
  [[nodiscard]] middleware::QueueWriter<T, N> writer(QueueChannel<T, N>& c, std::string_view task) {
    connect(c.id, "queue", N, task, true);
    return middleware::QueueWriter<T, N>(c.q);
  }
  template <typename T, std::size_t N>
  [[nodiscard]] middleware::QueueReader<T, N> reader(QueueChannel<T, N>& c, std::string_view task) {
    connect(c.id, "queue", N, task, false);
    return middleware::QueueReader<T, N>(c.q);
  }
  /// A queue owned elsewhere (the DeadlineMonitor's events), produced by `producer`.
  template <typename T, std::size_t N>
  [[nodiscard]] middleware::QueueReader<T, N> reader(middleware::SpscQueue<T, N>& q, ChannelId id,
                                                     std::string_view producer, std::string_view task) {
    connect(id, "queue", N, producer, true);
    connect(id, "queue", N, task, false);
    return middleware::QueueReader<T, N>(q);
  }
  template <typename T>
  [[nodiscard]] middleware::MailboxWriter<T> writer(MailboxChannel<T>& c, std::string_view task) {
    connect(c.id, "mailbox", 0, task, true);
    return middleware::MailboxWriter<T>(c.box);
  }
  template <typename T>
  [[nodiscard]] middleware::MailboxReader<T> reader(MailboxChannel<T>& c, std::string_view task) {
    connect(c.id, "mailbox", 0, task, false);
    return middleware::MailboxReader<T>(c.box);
  }

  [[nodiscard]] const std::vector<TaskInfo>& tasks() const noexcept { return tasks_; }
  [[nodiscard]] const std::vector<ChannelInfo>& channels() const noexcept { return channels_; }

  /// One line per task (`task NAME rate_hz=… deadline_ms=… priority=… cpu=… in=[…] out=[…]`),
  /// then one per channel (`channel NAME TYPE queue|mailbox PRODUCER -> CONSUMERS`).
  [[nodiscard]] std::string text() const;
  /// The same graph as a Mermaid flowchart (tasks as nodes, channels as labelled edges).
  [[nodiscard]] std::string mermaid() const;

 private:
  void connect(ChannelId id, const char* kind, std::size_t capacity, std::string_view task, bool produces);
  TaskInfo& taskInfo(std::string_view task);

  std::vector<TaskInfo> tasks_;
  std::vector<ChannelInfo> channels_;  ///< in the order first connected
};

}  // namespace aerobat::apps
