#pragma once
/// \file writer.hpp
/// Typed DDS data writer of one topic (its own topic entity, deleted with it).
///
/// Threads: construct/destroy on one thread; write() and the status getters from one thread
/// at a time (in the stack: the telemetry task's). write() may block inside Cyclone, longer
/// when a reliable reader lags, which is why only the non-real-time telemetry task writes
/// (DESIGN.md §6; figures in docs/benchmarks.md).

#include <cstdint>
#include <string>

#include "aerobat/dds/dds_error.hpp"
#include "aerobat/dds/entity.hpp"
#include "aerobat/dds/participant.hpp"
#include "aerobat/dds/topics.hpp"

namespace aerobat::dds {

template <typename T>
class Writer {
 public:
  /// Throws DdsError when the topic or the writer cannot be created.
  Writer(const Participant& participant, TopicId id, const Qos& qos) : id_(id) {
    const std::string name(topicName(id));
    topic_ = Entity(check(dds_create_topic(participant.handle(), &descriptorOf<T>(), name.c_str(), nullptr, nullptr),
                          "dds_create_topic"));
    writer_ = Entity(check(dds_create_writer(participant.handle(), topic_.get(), qos.get(), nullptr), "dds_create_writer"));
  }

  /// Writes one sample; false (and counted in failures()) when Cyclone refuses it.
  [[nodiscard]] bool write(const T& sample) noexcept {
    const bool ok = dds_write(writer_.get(), &sample) >= 0;
    if (!ok) ++failures_;
    return ok;
  }

  [[nodiscard]] std::uint64_t failures() const noexcept { return failures_; }
  [[nodiscard]] TopicId topic() const noexcept { return id_; }
  [[nodiscard]] dds_entity_t handle() const noexcept { return writer_.get(); }
  /// Readers currently matched.
  [[nodiscard]] std::uint32_t matchedReaders() const noexcept {
    dds_publication_matched_status_t s{};
    return dds_get_publication_matched_status(writer_.get(), &s) >= 0 ? s.current_count : 0;
  }
  /// Offered-deadline misses so far (topics with a deadline QoS).
  [[nodiscard]] std::uint32_t offeredDeadlineMissed() const noexcept {
    dds_offered_deadline_missed_status_t s{};
    return dds_get_offered_deadline_missed_status(writer_.get(), &s) >= 0 ? s.total_count : 0;
  }

 private:
  TopicId id_;
  Entity topic_;
  Entity writer_;
  std::uint64_t failures_ = 0;
};

}  // namespace aerobat::dds
