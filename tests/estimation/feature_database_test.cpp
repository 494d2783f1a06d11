#include "aerobat/estimation/feature_database.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

namespace aerobat::estimation {
namespace {

FeatureFrame frameWith(const std::vector<std::int64_t>& ids) {
  FeatureFrame f;
  for (const std::int64_t id : ids) {
    StereoFeature s;
    s.id = id;
    s.uv_left = {100.0 + id, 50.0};
    s.uv_right = {90.0 + id, 50.0};
    f.features.push_back(s);
  }
  return f;
}

std::vector<std::int64_t> ids(const std::vector<FeatureTrack>& tracks) {
  std::vector<std::int64_t> out;
  for (const auto& t : tracks) out.push_back(t.id);
  return out;
}

TEST(FeatureDatabase, SelectsLostTracksLongestFirst) {
  FeatureDatabase db;
  db.add(frameWith({1, 2, 3}), 1);
  db.add(frameWith({1, 2, 3}), 2);
  db.add(frameWith({1, 3, 4}), 3);
  db.add(frameWith({1, 4}), 4);  // 2 lost at 3 (2 obs), 3 lost at 4 (3 obs)
  EXPECT_EQ(ids(db.select(4, nullptr, 2, 10)), (std::vector<std::int64_t>{3, 2}));
  EXPECT_EQ(ids(db.select(4, nullptr, 3, 10)), (std::vector<std::int64_t>{3}));
  EXPECT_EQ(ids(db.select(4, nullptr, 2, 1)), (std::vector<std::int64_t>{3}));  // cap
}

TEST(FeatureDatabase, SelectsTracksSeenInTheClonePendingMarginalisation) {
  FeatureDatabase db;
  for (std::uint64_t c = 1; c <= 4; ++c) db.add(frameWith({1, static_cast<std::int64_t>(10 + c)}), c);
  const std::uint64_t oldest = 1;
  // Track 1 spans the whole window and is still tracked: used because clone 1 goes away.
  EXPECT_EQ(ids(db.select(4, &oldest, 3, 10)), (std::vector<std::int64_t>{1}));
  EXPECT_TRUE(db.select(4, nullptr, 3, 10).empty());
}

TEST(FeatureDatabase, ConsumeDropsLostAndUsedObservations) {
  FeatureDatabase db;
  db.add(frameWith({1, 2}), 1);
  db.add(frameWith({1, 2}), 2);
  db.add(frameWith({1}), 3);  // 2 is lost
  db.consume(3, {1});
  EXPECT_EQ(db.find(2), nullptr);  // lost: gone, used or not
  EXPECT_EQ(db.find(1), nullptr);  // used: its observations are spent
  db.add(frameWith({1}), 4);
  ASSERT_NE(db.find(1), nullptr);
  EXPECT_EQ(db.find(1)->observations.size(), 1U);  // starts afresh
}

TEST(FeatureDatabase, RemoveCloneDropsItsObservationsAndEmptyTracks) {
  FeatureDatabase db;
  db.add(frameWith({1, 2}), 1);
  db.add(frameWith({1}), 2);
  db.removeClone(1);
  EXPECT_EQ(db.find(2), nullptr);
  ASSERT_NE(db.find(1), nullptr);
  EXPECT_EQ(db.find(1)->observations.front().clone_id, 2U);
}

TEST(FeatureDatabase, SkipsNonFiniteObservations) {
  FeatureDatabase db;
  FeatureFrame f = frameWith({1, 2});
  f.features[1].uv_left.x() = std::numeric_limits<double>::quiet_NaN();
  db.add(f, 1);
  EXPECT_EQ(db.size(), 1U);
}

}  // namespace
}  // namespace aerobat::estimation
