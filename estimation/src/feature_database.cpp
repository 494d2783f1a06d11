#include "aerobat/estimation/feature_database.hpp"

#include <algorithm>

namespace aerobat::estimation {

void FeatureDatabase::add(const FeatureFrame& frame, std::uint64_t clone_id) {
  for (const StereoFeature& f : frame.features) {
    if (!f.uv_left.allFinite() || !f.uv_right.allFinite()) continue;
    FeatureTrack& t = tracks_[f.id];
    t.id = f.id;
    if (!t.observations.empty() && t.observations.back().clone_id == clone_id) continue;  // duplicate id
    t.observations.push_back({clone_id, f.uv_left, f.uv_right});
    t.last_clone_id = clone_id;
  }
}

std::vector<FeatureTrack> FeatureDatabase::select(std::uint64_t newest_clone_id, const std::uint64_t* oldest_clone_id,
                                                  int min_track_length, int max_features) const {
  std::vector<const FeatureTrack*> candidates;
  for (const auto& [id, t] : tracks_) {
    if (static_cast<int>(t.observations.size()) < min_track_length) continue;
    const bool lost = t.last_clone_id != newest_clone_id;
    const bool in_oldest = oldest_clone_id != nullptr && t.observations.front().clone_id == *oldest_clone_id;
    if (lost || in_oldest) candidates.push_back(&t);
  }
  // Longest tracks carry the most information; ties by id keep the order deterministic.
  std::sort(candidates.begin(), candidates.end(), [](const FeatureTrack* a, const FeatureTrack* b) {
    if (a->observations.size() != b->observations.size()) return a->observations.size() > b->observations.size();
    return a->id < b->id;
  });
  if (static_cast<int>(candidates.size()) > max_features) candidates.resize(static_cast<std::size_t>(max_features));
  std::vector<FeatureTrack> out;
  out.reserve(candidates.size());
  for (const FeatureTrack* t : candidates) out.push_back(*t);
  return out;
}

void FeatureDatabase::consume(std::uint64_t newest_clone_id, const std::vector<std::int64_t>& used_ids) {
  for (const std::int64_t id : used_ids) {
    auto it = tracks_.find(id);
    if (it != tracks_.end()) it->second.observations.clear();
  }
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const bool lost = it->second.last_clone_id != newest_clone_id;
    if (lost || it->second.observations.empty()) {
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

void FeatureDatabase::removeClone(std::uint64_t clone_id) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    auto& obs = it->second.observations;
    obs.erase(std::remove_if(obs.begin(), obs.end(),
                             [clone_id](const FeatureObservation& o) { return o.clone_id <= clone_id; }),
              obs.end());
    if (obs.empty()) {
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

const FeatureTrack* FeatureDatabase::find(std::int64_t id) const {
  auto it = tracks_.find(id);
  return it == tracks_.end() ? nullptr : &it->second;
}

}  // namespace aerobat::estimation
