#pragma once
/// \file dds_subscriber.hpp
/// A reader of every aerobat topic (dds::kAllTopics) on one participant, woken by one waitset:
/// what the external tools subscribe with (`aerobat monitor`, `aerobat foxglove`). It takes
/// samples on loan and hands each to a callback, `f(dds::TopicId, const T&, core::TimeNs
/// t_recv_ns)` with T the topic's IDL type, in reception order per topic.
///
/// Threads: construct, poll and destroy on one thread; Cyclone's own threads receive.

#include <memory>
#include <string>

#include "aerobat/core/time.hpp"
#include "aerobat/dds/dds_error.hpp"
#include "aerobat/dds/participant.hpp"
#include "aerobat/dds/reader.hpp"
#include "aerobat/dds/topics.hpp"

namespace aerobat::apps {

/// One topic's reader and, for a state topic, its deadline watcher.
template <typename T>
struct TopicSub {
  /// History depth of a reader: deep enough for a burst of state samples; images are large and
  /// only the newest matters.
  static int depthOf(dds::TopicId topic) noexcept { return topic == dds::TopicId::kCamera ? 4 : 256; }

  TopicSub(const dds::Participant& p, dds::TopicId topic)
      : id(topic), reader(p, topic, dds::readerQos(topic, depthOf(topic))) {}
  dds::TopicId id;
  dds::Reader<T> reader;
  /// State topics: a second reader requesting the deadline the writer offers (known once a
  /// writer matched), whose requested-deadline-missed status the monitor shows.
  std::unique_ptr<dds::Reader<T>> watch;
  core::TimeNs deadline_ns = 0;
};

class DdsSubscriber {
 public:
  /// Throws dds::DdsError when DDS cannot start, std::invalid_argument for a bad domain or
  /// interface name.
  DdsSubscriber(int domain, const std::string& interface_name)
      : participant_(domain, interface_name),
        truth_(participant_, dds::TopicId::kTruth),
        estimate_(participant_, dds::TopicId::kEstimate),
        control_(participant_, dds::TopicId::kControl),
        trajectory_(participant_, dds::TopicId::kTrajectory),
        map_(participant_, dds::TopicId::kMap),
        frontiers_(participant_, dds::TopicId::kFrontiers),
        task_stats_(participant_, dds::TopicId::kTaskStats),
        events_(participant_, dds::TopicId::kEvents),
        camera_(participant_, dds::TopicId::kCamera),
        waitset_(dds::check(dds_create_waitset(participant_.handle()), "dds_create_waitset")) {
    forEach([&](auto& s) {
      dds::check(dds_set_status_mask(s.reader.handle(), DDS_DATA_AVAILABLE_STATUS), "dds_set_status_mask");
      dds::check(dds_waitset_attach(waitset_.get(), s.reader.handle(), 0), "dds_waitset_attach");
    });
  }

  [[nodiscard]] const dds::Participant& participant() const noexcept { return participant_; }

  /// Blocks until some reader has data or `max_wait_ns` passed (whichever is first).
  void wait(core::TimeNs max_wait_ns) { (void)dds_waitset_wait(waitset_.get(), nullptr, 0, max_wait_ns); }

  /// Takes every available sample of every topic: `f(id, sample, t_recv_ns)` for each.
  template <typename F>
  void takeAll(F&& f) {
    forEach([&](auto& s) {
      (void)s.reader.takeEach([&](const auto& m, const dds_sample_info_t&) { f(s.id, m, dds::monotonicNowNs()); });
    });
  }

  /// `f(TopicSub<T>&)` for every topic, in dds::kAllTopics order.
  template <typename F>
  void forEach(F&& f) {
    f(truth_);
    f(estimate_);
    f(control_);
    f(trajectory_);
    f(map_);
    f(frontiers_);
    f(task_stats_);
    f(events_);
    f(camera_);
  }

 private:
  dds::Participant participant_;
  TopicSub<aerobat_msg_VehicleState> truth_, estimate_;
  TopicSub<aerobat_msg_ControlInput> control_;
  TopicSub<aerobat_msg_Trajectory> trajectory_;
  TopicSub<aerobat_msg_OccupancyGrid2D> map_;
  TopicSub<aerobat_msg_Frontiers> frontiers_;
  TopicSub<aerobat_msg_TaskStats> task_stats_;
  TopicSub<aerobat_msg_Event> events_;
  TopicSub<aerobat_msg_Image> camera_;
  dds::Entity waitset_;
};

}  // namespace aerobat::apps
