// SortedIdMap against std::map<int64_t, int> under the same random operations: the same
// entries in the same (id) order after every one, and the same answers.
#include "sim/slam/sorted_id_map.h"

#include <map>
#include <random>
#include <stdexcept>
#include <vector>

#include "gtest/gtest.h"

namespace uavrecon::slam {
namespace {

std::vector<std::pair<int64_t, int>> Entries(const SortedIdMap& m) { return {m.begin(), m.end()}; }
std::vector<std::pair<int64_t, int>> Entries(const std::map<int64_t, int>& m) { return {m.begin(), m.end()}; }

TEST(SortedIdMapTest, BehavesAsAStdMapInIdOrder) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int64_t> id(-20, 60);
  std::uniform_int_distribution<int> op(0, 5);
  SortedIdMap ours;
  std::map<int64_t, int> expected;
  for (int step = 0; step < 5000; ++step) {
    const int64_t key = id(rng);
    switch (op(rng)) {
      case 0:
      case 1:
        ours[key] += step;
        expected[key] += step;
        break;
      case 2: {
        auto o = ours.find(key);
        auto e = expected.find(key);
        ASSERT_EQ(o == ours.end(), e == expected.end()) << "step " << step;
        if (o != ours.end()) {
          ASSERT_EQ(o->second, e->second);
          ours.erase(o);
          expected.erase(e);
        }
        break;
      }
      case 3:
        ASSERT_EQ(ours.erase(key), expected.erase(key)) << "step " << step;
        break;
      case 4:
        ASSERT_EQ(ours.count(key), expected.count(key)) << "step " << step;
        if (expected.count(key)) {
          ASSERT_EQ(ours.at(key), expected.at(key));
        } else {
          EXPECT_THROW(ours.at(key), std::out_of_range);
        }
        break;
      default:
        if (step % 500 == 0) {
          ours.clear();
          expected.clear();
        }
    }
    ASSERT_EQ(ours.size(), expected.size()) << "step " << step;
    ASSERT_EQ(ours.empty(), expected.empty());
    ASSERT_EQ(Entries(ours), Entries(expected)) << "step " << step;
  }
}

}  // namespace
}  // namespace uavrecon::slam
