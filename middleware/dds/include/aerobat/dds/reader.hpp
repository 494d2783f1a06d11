#pragma once
/// \file reader.hpp
/// Typed DDS data reader of one topic (its own topic entity, deleted with it). Samples are
/// taken on loan (no copy, no allocation by the caller) and handed to a callback.
///
/// Threads: construct/destroy on one thread; takeEach() and the status getters from one
/// thread at a time.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "aerobat/dds/dds_error.hpp"
#include "aerobat/dds/entity.hpp"
#include "aerobat/dds/participant.hpp"
#include "aerobat/dds/topics.hpp"

namespace aerobat::dds {

template <typename T>
class Reader {
 public:
  static constexpr std::size_t kBatch = 64;

  /// Throws DdsError when the topic or the reader cannot be created.
  Reader(const Participant& participant, TopicId id, const Qos& qos) : id_(id) {
    const std::string name(topicName(id));
    topic_ = Entity(check(dds_create_topic(participant.handle(), &descriptorOf<T>(), name.c_str(), nullptr, nullptr),
                          "dds_create_topic"));
    reader_ = Entity(check(dds_create_reader(participant.handle(), topic_.get(), qos.get(), nullptr), "dds_create_reader"));
  }

  /// Takes every available sample and calls `f(const T&, const dds_sample_info_t&)` for each
  /// valid one, in reception order. Returns the number of valid samples; a negative Cyclone
  /// code on failure.
  template <typename F>
  std::int64_t takeEach(F&& f) {
    std::int64_t total = 0;
    for (;;) {
      std::array<void*, kBatch> ptrs{};  // null: Cyclone lends its own buffers
      std::array<dds_sample_info_t, kBatch> infos{};
      const dds_return_t n = dds_take(reader_.get(), ptrs.data(), infos.data(), kBatch, kBatch);
      if (n < 0) return n;
      if (n == 0) return total;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[static_cast<std::size_t>(i)].valid_data) continue;
        f(*static_cast<const T*>(ptrs[static_cast<std::size_t>(i)]), infos[static_cast<std::size_t>(i)]);
        ++total;
      }
      (void)dds_return_loan(reader_.get(), ptrs.data(), n);
      if (static_cast<std::size_t>(n) < kBatch) return total;
    }
  }

  [[nodiscard]] TopicId topic() const noexcept { return id_; }
  [[nodiscard]] dds_entity_t handle() const noexcept { return reader_.get(); }
  /// Writers currently matched.
  [[nodiscard]] std::uint32_t matchedWriters() const noexcept {
    dds_subscription_matched_status_t s{};
    return dds_get_subscription_matched_status(reader_.get(), &s) >= 0 ? s.current_count : 0;
  }
  /// Requested-deadline misses so far (a reader created with a deadline QoS).
  [[nodiscard]] std::uint32_t requestedDeadlineMissed() const noexcept {
    dds_requested_deadline_missed_status_t s{};
    return dds_get_requested_deadline_missed_status(reader_.get(), &s) >= 0 ? s.total_count : 0;
  }
  /// Samples Cyclone reported lost before they reached this reader's history.
  [[nodiscard]] std::uint32_t samplesLost() const noexcept {
    dds_sample_lost_status_t s{};
    return dds_get_sample_lost_status(reader_.get(), &s) >= 0 ? s.total_count : 0;
  }
  /// The deadline a matched writer offers, ns; 0 when no writer is matched or it offers none.
  [[nodiscard]] core::TimeNs offeredDeadlineNs() const {
    std::array<dds_instance_handle_t, 4> pubs{};
    const dds_return_t n = dds_get_matched_publications(reader_.get(), pubs.data(), pubs.size());
    for (dds_return_t i = 0; i < n; ++i) {
      dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_.get(), pubs[static_cast<std::size_t>(i)]);
      if (!ep) continue;
      dds_duration_t d = DDS_INFINITY;
      const bool got = ep->qos && dds_qget_deadline(ep->qos, &d);
      dds_builtintopic_free_endpoint(ep);
      if (got && d != DDS_INFINITY && d > 0) return d;
    }
    return 0;
  }

 private:
  TopicId id_;
  Entity topic_;
  Entity reader_;
};

}  // namespace aerobat::dds
