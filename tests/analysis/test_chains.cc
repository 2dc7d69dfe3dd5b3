// Chains on hand-built contact networks, one test per criterion; P(i); the mass–size fit.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/chains.h"
#include "core/input_error.h"

using namespace airgrain;
using namespace airgrain::analysis;

namespace {
constexpr double r = 1e-4; // grain radius, m

// Grains 0..n-1 on the x axis, 3r apart (not touching) unless the test moves them.
Snapshot grains(int n) {
  Snapshot s;
  for (int i = 0; i < n; ++i) {
    s.id.push_back(100 + i);
    s.position.emplace_back(3 * r * i, 0, 0);
    s.radius.push_back(r);
    s.velocity.emplace_back();
  }
  s.index_ids();
  s.has_contacts = true;
  return s;
}

void contact(Snapshot& s, int i, int j, bool sliding = false, double age = 1.0) {
  Contact c;
  c.id_i = 100 + i;
  c.id_j = j < 0 ? j : 100 + j;
  c.normal = {1, 0, 0};
  c.branch = {2 * r, 0, 0};
  c.overlap = 1e-7;
  c.fn = 1e-3;
  c.sliding = sliding;
  c.age = age;
  s.contacts.contacts.push_back(c);
}

std::vector<std::size_t> sizes(const Snapshot& s, const ChainCriteria& c) {
  return find_chains(s, c).sizes();
}
} // namespace

TEST(Chains, TouchingComponentsAndBeadProbability) {
  Snapshot s = grains(7);
  contact(s, 0, 1);
  contact(s, 1, 2);
  contact(s, 2, 0); // a loop changes nothing
  contact(s, 3, 4);
  contact(s, 5, -1); // a wall contact does not bond grains
  const Chains ch = find_chains(s, {});
  EXPECT_EQ(ch.sizes(), (std::vector<std::size_t>{3, 2, 1, 1}));
  EXPECT_EQ(ch.chain_of[0], ch.chain_of[2]);
  EXPECT_NE(ch.chain_of[2], ch.chain_of[3]);
  const ChainSizeDistribution d = chain_size_distribution(ch);
  ASSERT_EQ(d.size, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_EQ(d.n_chains, (std::vector<std::size_t>{2, 1, 1}));
  // P(i) = i n_i / N with N = 7 beads.
  EXPECT_DOUBLE_EQ(d.bead_probability[0], 2.0 / 7);
  EXPECT_DOUBLE_EQ(d.bead_probability[1], 2.0 / 7);
  EXPECT_DOUBLE_EQ(d.bead_probability[2], 3.0 / 7);
}

TEST(Chains, TouchToleranceBondsNearGrains) {
  Snapshot s = grains(4);
  // Grains 2 and 3 at a surface gap of 1 µm, without a contact entry.
  s.position[3] = s.position[2] + Vec3(2 * r + 1e-6, 0, 0);
  contact(s, 0, 1);
  ChainCriteria c;
  EXPECT_EQ(sizes(s, c), (std::vector<std::size_t>{2, 1, 1}));
  c.touch_tolerance = 0.5e-6; // below the gap
  EXPECT_EQ(sizes(s, c), (std::vector<std::size_t>{2, 1, 1}));
  c.touch_tolerance = 2e-6; // above it
  EXPECT_EQ(sizes(s, c), (std::vector<std::size_t>{2, 2}));
  // Grain 1 sits 1 r from grain 2's surface (gap 3r − 2r = r): a huge tolerance joins all.
  c.touch_tolerance = 1.01 * r;
  EXPECT_EQ(sizes(s, c), (std::vector<std::size_t>{4}));
}

TEST(Chains, NotSlidingCriterion) {
  Snapshot s = grains(5);
  contact(s, 0, 1);
  contact(s, 1, 2, /*sliding=*/true);
  contact(s, 2, 3);
  contact(s, 3, 4);
  ChainCriteria c;
  EXPECT_EQ(sizes(s, c), (std::vector<std::size_t>{5}));
  c.not_sliding = true;
  EXPECT_EQ(sizes(s, c), (std::vector<std::size_t>{3, 2}));
}

TEST(Chains, ContactAgeCriterion) {
  Snapshot s = grains(6);
  contact(s, 0, 1, false, 5e-3);
  contact(s, 1, 2, false, 1e-3);
  contact(s, 2, 3, false, 5e-3);
  contact(s, 4, 5, false, 2e-3);
  ChainCriteria c;
  c.min_contact_age = 1.5e-3;
  EXPECT_EQ(sizes(s, c), (std::vector<std::size_t>{2, 2, 2}));
  c.min_contact_age = 3e-3;
  EXPECT_EQ(sizes(s, c), (std::vector<std::size_t>{2, 2, 1, 1}));
  c.min_contact_age = 0;
  EXPECT_EQ(sizes(s, c), (std::vector<std::size_t>{4, 2}));
  // A tolerance pair has no history: with an age required it never bonds.
  s.position[5] = s.position[4] + Vec3(2 * r, 0, 0);
  c.min_contact_age = 3e-3;
  c.touch_tolerance = 1e-6;
  EXPECT_EQ(sizes(s, c), (std::vector<std::size_t>{2, 2, 1, 1}));
}

TEST(Chains, UnknownIdIsRejected) {
  Snapshot s = grains(2);
  contact(s, 0, 7); // id 107 does not exist
  EXPECT_THROW(find_chains(s, {}), std::invalid_argument);
  s.id[1] = s.id[0];
  EXPECT_THROW(s.index_ids(), InputError);
}

TEST(Chains, MassSizeExponentOfStraightChains) {
  // Straight chains of k touching beads: m ∝ k, R_g = 2r √((k² − 1)/12) ∝ k for large k, so the
  // mass–size exponent is 1 up to the finite-size factor √(1 − 1/k²) (slope change < 0.01 for
  // k ≥ 5).
  Snapshot s;
  int next = 0;
  for (int k = 5; k <= 40; k += 5) {
    for (int b = 0; b < k; ++b) {
      s.id.push_back(next);
      s.position.emplace_back(2 * r * b, 10 * r * k, 0);
      s.radius.push_back(r);
      s.velocity.emplace_back();
      if (b > 0) {
        Contact c;
        c.id_i = next;
        c.id_j = next - 1;
        c.normal = {1, 0, 0};
        c.branch = {2 * r, 0, 0};
        s.contacts.contacts.push_back(c);
      }
      ++next;
    }
  }
  s.has_contacts = true;
  s.index_ids();
  const Chains ch = find_chains(s, {});
  ASSERT_EQ(ch.members.size(), 8u);
  const auto shapes = chain_shapes(ch, s, 2500);
  EXPECT_NEAR(shapes[0].mass, 40 * 2500 * 4.0 / 3 * M_PI * r * r * r, 1e-20);
  EXPECT_NEAR(shapes[0].radius_of_gyration, 2 * r * std::sqrt((40.0 * 40 - 1) / 12), 1e-12);
  const LinearFit f = mass_size_fit(shapes, 5);
  EXPECT_NEAR(f.slope, 1.0, 0.01);
}
