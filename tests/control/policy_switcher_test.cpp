// control::PolicySwitcher: policies that arrive before their start wait in arrival order, the
// newest started one is active while it covers the time, and invalid ones are ignored.
#include <gtest/gtest.h>

#include "aerobat/control/policy_switcher.hpp"

namespace aerobat::control {
namespace {

constexpr core::TimeNs ms(double v) { return static_cast<core::TimeNs>(v * 1e6); }

/// A one-second policy starting at `t_start_ns`, tagged `seq`.
PolicySwitcher::PolicyPtr policy(std::uint64_t seq, core::TimeNs t_start_ns) {
  auto p = std::make_shared<TvlqrPolicy>();
  p->seq = seq;
  p->nominal.t_start_ns = t_start_ns;
  p->nominal.h_s = 0.5;
  for (int k = 0; k <= 2; ++k) {
    p->nominal.x.push_back(core::StateVector::Zero());
    p->nominal.xdot.push_back(core::StateVector::Zero());
    p->nominal.u.push_back(core::InputVector::Zero());
  }
  p->gains = {GainMatrix::Zero()};
  return p;
}

std::uint64_t seqAt(PolicySwitcher& s, core::TimeNs t) {
  const TvlqrPolicy* p = s.activeAt(t);
  return p ? p->seq : 0;
}

TEST(PolicySwitcher, AWaitingPolicyIsNotDisplacedByALaterOne) {
  PolicySwitcher s;
  EXPECT_EQ(seqAt(s, 0), 0U);
  EXPECT_FALSE(s.hadActive());
  s.offer(policy(1, ms(0)));
  EXPECT_EQ(seqAt(s, ms(0)), 1U);
  s.offer(policy(2, ms(300)));
  s.offer(policy(3, ms(500)));
  EXPECT_EQ(s.waiting(), 2U);
  EXPECT_EQ(seqAt(s, ms(299)), 1U);
  EXPECT_EQ(seqAt(s, ms(300)), 2U);
  EXPECT_EQ(seqAt(s, ms(500)), 3U);
  EXPECT_EQ(seqAt(s, ms(1500)), 3U);  // its last instant
  EXPECT_EQ(seqAt(s, ms(1501)), 0U);  // ran out: the caller holds level flight
  EXPECT_TRUE(s.hadActive());
}

TEST(PolicySwitcher, SkipsToTheNewestStartedOneAndDropsTheOldestWhenFull) {
  PolicySwitcher s;
  for (std::uint64_t k = 1; k <= PolicySwitcher::kMaxWaiting + 1; ++k) s.offer(policy(k, ms(100.0 * k)));
  EXPECT_EQ(s.waiting(), PolicySwitcher::kMaxWaiting);  // policy 1 was dropped
  EXPECT_EQ(seqAt(s, ms(150)), 0U);
  EXPECT_EQ(seqAt(s, ms(350)), 3U);  // 2 and 3 both started: the newest wins
}

TEST(PolicySwitcher, IgnoresNullAndInvalidPolicies) {
  PolicySwitcher s;
  s.offer(nullptr);
  s.offer(std::make_shared<TvlqrPolicy>());
  EXPECT_EQ(s.waiting(), 0U);
  EXPECT_EQ(seqAt(s, 0), 0U);
}

}  // namespace
}  // namespace aerobat::control
