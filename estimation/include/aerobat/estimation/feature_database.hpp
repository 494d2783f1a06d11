#pragma once
/// \file feature_database.hpp
/// Feature tracks over the clone window: for each feature id, its stereo observations, one per
/// clone. The MSCKF uses an observation once: after an update the observations used are
/// removed (the feature may go on collecting new ones).
///
/// Selection policy at each frame (the marginalisation policy of s_ukf_lg.hpp):
///   - tracks LOST in the newest frame with >= min_track_length observations;
///   - when the window is about to drop its oldest clone, tracks still tracked that were seen
///     in that clone (this includes tracks spanning the whole window);
/// longest first, at most `max_features`.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "aerobat/estimation/feature_frame.hpp"

namespace aerobat::estimation {

struct FeatureObservation {
  std::uint64_t clone_id = 0;
  Eigen::Vector2d uv_left = Eigen::Vector2d::Zero();
  Eigen::Vector2d uv_right = Eigen::Vector2d::Zero();
};

struct FeatureTrack {
  std::int64_t id = -1;
  std::vector<FeatureObservation> observations;  ///< oldest first
  std::uint64_t last_clone_id = 0;               ///< clone of the latest observation
};

class FeatureDatabase {
 public:
  /// Record the observations of `frame` under clone `clone_id`. Non-finite pixels are skipped.
  void add(const FeatureFrame& frame, std::uint64_t clone_id);

  /// Tracks to use in the update at the newest clone (file comment). `oldest_clone_id`: the
  /// clone about to be marginalised, or nullptr when the window is not full.
  [[nodiscard]] std::vector<FeatureTrack> select(std::uint64_t newest_clone_id, const std::uint64_t* oldest_clone_id,
                                                 int min_track_length, int max_features) const;

  /// After an update: drop lost tracks (used or not) and the observations of the used ones.
  void consume(std::uint64_t newest_clone_id, const std::vector<std::int64_t>& used_ids);
  /// After marginalising a clone: remove its observations (emptied tracks are dropped).
  void removeClone(std::uint64_t clone_id);

  void clear() noexcept { tracks_.clear(); }
  [[nodiscard]] std::size_t size() const noexcept { return tracks_.size(); }
  [[nodiscard]] const FeatureTrack* find(std::int64_t id) const;

 private:
  std::unordered_map<std::int64_t, FeatureTrack> tracks_;
};

}  // namespace aerobat::estimation
