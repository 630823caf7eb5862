// The inline-first list of the engine's neighbour lists against std::vector (LAMMPS-free).

#include "hs_small_list.h"

#include <gtest/gtest.h>

#include <random>
#include <utility>
#include <vector>

using namespace HardSphere;

namespace {
struct Entry {
  int a;
  long b;
};
using List = SmallList<Entry, 3>;

void expect_same(const List &l, const std::vector<Entry> &v)
{
  ASSERT_EQ(l.size(), v.size());
  for (size_t k = 0; k < v.size(); k++) {
    EXPECT_EQ(l[k].a, v[k].a);
    EXPECT_EQ(l[k].b, v[k].b);
  }
}
}    // namespace

// Random pushes, pops, overwrites and clears across the inline/heap boundary, copies and moves
// of lists on either side of it: always the contents of a std::vector fed the same operations.
TEST(SmallList, MatchesAVectorAcrossTheInlineLimit)
{
  std::mt19937_64 rng(3);
  std::vector<List> lists(6);
  std::vector<std::vector<Entry>> ref(6);
  for (int step = 0; step < 20000; step++) {
    const int w = static_cast<int>(rng() % 6), op = static_cast<int>(rng() % 10);
    List &l = lists[w];
    std::vector<Entry> &v = ref[w];
    if (op < 5) {
      const Entry e{step, -3L * step};
      l.push_back(e);
      v.push_back(e);
    } else if (op < 7 && !v.empty()) {
      l.pop_back();
      v.pop_back();
    } else if (op == 7 && !v.empty()) {
      const size_t k = rng() % v.size();
      l[k].a = v[k].a = -step;
    } else if (op == 8 && rng() % 8 == 0) {
      l.clear();
      v.clear();
      EXPECT_FALSE(l.on_heap());
    } else if (op == 9) {
      const int u = static_cast<int>(rng() % 6);
      if (rng() % 2) {
        lists[u] = lists[w];    // copy (also onto itself)
        ref[u] = ref[w];
      } else if (u != w) {
        lists[u] = std::move(lists[w]);
        ref[u] = std::move(ref[w]);
        lists[w].clear();
        ref[w].clear();
      }
    }
    expect_same(lists[w], ref[w]);
    EXPECT_EQ(lists[w].on_heap(), lists[w].capacity() > 3);
  }
  // a vector of lists that reallocates moves them intact
  for (int k = 0; k < 6; k++) expect_same(lists[k], ref[k]);
  lists.resize(200);
  for (int k = 0; k < 6; k++) expect_same(lists[k], ref[k]);
  const std::vector<List> copy(lists);
  for (int k = 0; k < 6; k++) expect_same(copy[k], ref[k]);
}
