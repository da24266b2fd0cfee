// H0 persistence of weighted graphs (plugin/persistence_h0.h) against the hand-worked cases of
// ../shared/reference/suspension-model.md ("Persistent homology") and paper App. C. Every
// value here is a copy of an input value or a sum of a few small integers, so the expectations
// are exact.

#include "persistence_h0.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using lbfs::persistence::canonical_links;
using lbfs::persistence::Diagram;
using lbfs::persistence::h0_diagram;
using lbfs::persistence::Link;

namespace {

std::vector<std::pair<double, double>> as_pairs(const Diagram &d)
{
  std::vector<std::pair<double, double>> out;
  for (const auto &p : d.pairs) out.emplace_back(p.birth, p.death);
  return out;
}

using PairList = std::vector<std::pair<double, double>>;

// App. C as a graph: vertices A..L = 0..11
std::vector<Link> appendix_c()
{
  enum { A, B, C, D, E, F, G, H, I, J, K, L };
  return {{A, B, 3}, {B, C, 8}, {D, E, 5}, {E, F, 6}, {G, H, 15}, {H, I, 20},
          {I, J, 22}, {F, G, 25}, {C, D, 30}, {K, L, 12}};
}

}    // namespace

TEST(PersistenceH0, AppendixCExample)
{
  const Diagram d = h0_diagram(appendix_c());
  // finite pairs first by birth, then the infinite ones (death -1) by birth
  EXPECT_EQ(as_pairs(d), (PairList{{5, 30}, {15, 25}, {3, -1}, {12, -1}}));
  EXPECT_EQ(d.total, 35.0);    // (30 - 5) + (25 - 15)
  EXPECT_EQ(d.finite, 2);
  EXPECT_EQ(d.infinite, 2);
  EXPECT_EQ(d.largest, 25.0);
}

TEST(PersistenceH0, AppendixCIndependentOfInputOrderAndIds)
{
  std::vector<Link> links = appendix_c();
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    std::shuffle(links.begin(), links.end(), rng);
    std::vector<Link> relabelled = links;
    for (Link &l : relabelled) {    // other ids, each link given from either end
      l.a = 1000 - 7 * l.a;
      l.b = 1000 - 7 * l.b;
      if (trial % 2) std::swap(l.a, l.b);
    }
    EXPECT_EQ(as_pairs(h0_diagram(relabelled)), (PairList{{5, 30}, {15, 25}, {3, -1}, {12, -1}}));
  }
}

TEST(PersistenceH0, PathWithIncreasingValuesNeverMerges)
{
  // path 1, 2, 3: every new link only extends the one component
  const Diagram d = h0_diagram({{0, 1, 1}, {1, 2, 2}, {2, 3, 3}});
  EXPECT_EQ(as_pairs(d), (PairList{{1, -1}}));
  EXPECT_EQ(d.total, 0.0);
  EXPECT_EQ(d.finite, 0);
  EXPECT_EQ(d.largest, 0.0);
}

TEST(PersistenceH0, TwoLinksJoinedByAThird)
{
  // A-B 2, C-D 1, B-C 5: the A-B component (born 2) dies at 5
  const Diagram d = h0_diagram({{0, 1, 2}, {2, 3, 1}, {1, 2, 5}});
  EXPECT_EQ(as_pairs(d), (PairList{{2, 5}, {1, -1}}));
  EXPECT_EQ(d.total, 3.0);
}

TEST(PersistenceH0, LoopsAndDuplicatesAddNothing)
{
  // triangle 1, 2, 3 plus the 1-link given again with a larger value, and a self-link
  const Diagram d = h0_diagram({{0, 1, 1}, {1, 2, 2}, {2, 0, 3}, {1, 0, 9}, {2, 2, 0.5}});
  EXPECT_EQ(as_pairs(d), (PairList{{1, -1}}));
}

TEST(PersistenceH0, DuplicateKeepsSmallestValue)
{
  const auto c = canonical_links({{4, 2, 7}, {2, 4, 3}, {1, 5, 3}, {3, 3, 1}});
  ASSERT_EQ(c.size(), 2u);
  // sorted by (value, a, b); (2,4) kept with 3
  EXPECT_EQ(c[0].a, 1);
  EXPECT_EQ(c[0].b, 5);
  EXPECT_EQ(c[1].a, 2);
  EXPECT_EQ(c[1].b, 4);
  EXPECT_EQ(c[1].value, 3.0);
}

TEST(PersistenceH0, EqualValuesGiveNoZeroLengthPairs)
{
  // A-B 1, C-D 2, B-C 2: whether C-D or B-C comes first, nothing with persistence is born
  const PairList want{{1, -1}};
  EXPECT_EQ(as_pairs(h0_diagram({{0, 1, 1}, {2, 3, 2}, {1, 2, 2}})), want);
  EXPECT_EQ(as_pairs(h0_diagram({{0, 1, 1}, {1, 2, 2}, {2, 3, 2}})), want);
  // two components of equal birth: one of them dies, the diagram is the same either way
  EXPECT_EQ(as_pairs(h0_diagram({{0, 1, 1}, {2, 3, 1}, {1, 2, 4}})), (PairList{{1, 4}, {1, -1}}));
}

TEST(PersistenceH0, StarOfComponentsElderRule)
{
  // three links born 1, 2, 3 hung on hub H by links 10, 11, 12: the hub's first link (10)
  // joins H to the 1-component, then 2 dies at 11 and 3 at 12
  const Diagram d = h0_diagram({{0, 1, 1}, {2, 3, 2}, {4, 5, 3}, {9, 0, 10}, {9, 2, 11}, {9, 4, 12}});
  EXPECT_EQ(as_pairs(d), (PairList{{2, 11}, {3, 12}, {1, -1}}));
  EXPECT_EQ(d.total, 18.0);
  EXPECT_EQ(d.largest, 9.0);
}

TEST(PersistenceH0, EmptyGraph)
{
  const Diagram d = h0_diagram({});
  EXPECT_TRUE(d.pairs.empty());
  EXPECT_EQ(d.total, 0.0);
  EXPECT_EQ(d.finite + d.infinite, 0);
}

TEST(PersistenceH0, RejectsNegativeAndNonFiniteValues)
{
  EXPECT_THROW(h0_diagram({{0, 1, -1.0}}), std::invalid_argument);
  EXPECT_THROW(h0_diagram({{0, 1, std::nan("")}}), std::invalid_argument);
  EXPECT_THROW(h0_diagram({{0, 1, HUGE_VAL}}), std::invalid_argument);
}
