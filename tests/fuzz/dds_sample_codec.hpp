#pragma once
/// \file dds_sample_codec.hpp
/// A topic's samples to and from the bytes on the wire — the serialized payload of an RTPS
/// DATA message, CDR with its 4-byte encapsulation header — through Cyclone DDS's own code
/// for the topic's type: decode() is what a DataReader does with a received payload before
/// `aerobat monitor` takes the sample (ddsi_serdata_from_ser_iov checks and normalizes the
/// bytes, to_sample deserializes them), encode() what a DataWriter does. For the DDS sample
/// fuzz target and its corpus; nothing is sent (one participant on kFuzzDomain, `lo`).
///
/// Threads: one.

#include <array>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>

#include "aerobat/dds/participant.hpp"
#include "aerobat/dds/reader.hpp"
#include "aerobat/dds/topics.hpp"
#include "aerobat/dds/writer.hpp"

namespace aerobat::fuzz {

/// A domain no test or shipped mission uses.
inline constexpr int kFuzzDomain = 229;

class SampleCodec {
 public:
  SampleCodec() : participant_(kFuzzDomain, "lo") {
    learnType<aerobat_msg_VehicleState>(dds::TopicId::kTruth);
    learnType<aerobat_msg_VehicleState>(dds::TopicId::kEstimate);
    learnType<aerobat_msg_ControlInput>(dds::TopicId::kControl);
    learnType<aerobat_msg_Trajectory>(dds::TopicId::kTrajectory);
    learnType<aerobat_msg_OccupancyGrid2D>(dds::TopicId::kMap);
    learnType<aerobat_msg_Frontiers>(dds::TopicId::kFrontiers);
    learnType<aerobat_msg_TaskStats>(dds::TopicId::kTaskStats);
    learnType<aerobat_msg_Event>(dds::TopicId::kEvents);
    learnType<aerobat_msg_Image>(dds::TopicId::kCamera);
  }

  /// The payload a writer of topic `id` sends for `sample`.
  template <typename T>
  [[nodiscard]] std::string encode(dds::TopicId id, const T& sample) const {
    ddsi_serdata* sd = ddsi_serdata_from_sample(type(id), SDK_DATA, &sample);
    if (sd == nullptr) throw std::runtime_error("ddsi_serdata_from_sample failed");
    std::string bytes(ddsi_serdata_size(sd), '\0');
    ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
    ddsi_serdata_unref(sd);
    return bytes;
  }

  /// Decode `bytes` as a sample of topic `id` (type T) the way a reader does, and call
  /// `f(const T&)` with it. False when Cyclone refuses the bytes (a reader drops them).
  template <typename T, typename F>
  bool decode(dds::TopicId id, std::string_view bytes, F&& f) const {
    ddsrt_iovec_t iov{};
    iov.iov_base = const_cast<char*>(bytes.data());
    iov.iov_len = static_cast<ddsrt_iov_len_t>(bytes.size());
    ddsi_serdata* sd = ddsi_serdata_from_ser_iov(type(id), SDK_DATA, 1, &iov, bytes.size());
    if (sd == nullptr) return false;
    // Exactly one T on the heap, so reading past it is a sanitizer report.
    const auto sample = std::make_unique<T>();
    const bool ok = ddsi_serdata_to_sample(sd, sample.get(), nullptr, nullptr);
    if (ok) f(static_cast<const T&>(*sample));
    ddsi_sertype_free_sample(type(id), sample.get(), DDS_FREE_CONTENTS);
    ddsi_serdata_unref(sd);
    return ok;
  }

 private:
  /// Cyclone keeps a topic's type (its sertype) inside the topic entity; the one public way
  /// to it is a sample's serdata. One sample is written and taken back locally.
  template <typename T>
  void learnType(dds::TopicId id) {
    auto writer = std::make_unique<dds::Writer<T>>(participant_, id, dds::writerQos(id));
    auto reader = std::make_unique<dds::Reader<T>>(participant_, id, dds::readerQos(id));
    const T sample{};
    if (!writer->write(sample)) throw std::runtime_error("SampleCodec: dds_write failed");
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info{};
    if (dds_takecdr(reader->handle(), &sd, 1, &info, 0) != 1 || sd == nullptr) {
      throw std::runtime_error("SampleCodec: dds_takecdr found no sample");
    }
    types_[static_cast<std::size_t>(id)] = sd->type;
    ddsi_serdata_unref(sd);
    holders_[static_cast<std::size_t>(id)] = std::make_unique<Holder<T>>(std::move(writer), std::move(reader));
  }

  [[nodiscard]] const ddsi_sertype* type(dds::TopicId id) const { return types_.at(static_cast<std::size_t>(id)); }

  /// Keeps a topic's entities, and so its sertype, alive.
  struct HolderBase {
    virtual ~HolderBase() = default;
  };
  template <typename T>
  struct Holder : HolderBase {
    Holder(std::unique_ptr<dds::Writer<T>> w, std::unique_ptr<dds::Reader<T>> r) : writer(std::move(w)), reader(std::move(r)) {}
    std::unique_ptr<dds::Writer<T>> writer;
    std::unique_ptr<dds::Reader<T>> reader;
  };

  dds::Participant participant_;
  std::array<const ddsi_sertype*, dds::kAllTopics.size()> types_{};
  std::array<std::unique_ptr<HolderBase>, dds::kAllTopics.size()> holders_{};
};

}  // namespace aerobat::fuzz
