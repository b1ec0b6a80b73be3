// A small map from ids to ints kept as a vector sorted by id: std::map's order and the
// operations the SLAM map uses, without a heap node per entry. A map point has 2-10
// observations, a keyframe tens of covisible ones; walking their trees (a cache miss per
// node) was a large part of SLAM's time, which runs at a fraction of the instructions per
// second of the rest of a mission (issue 20, docs/slam.md). Iteration is in increasing id,
// as std::map's, so every loop over it, and so every result, is the same.
//
// Inserting or erasing invalidates iterators and references, as a vector's (std::map's do
// not): no caller holds one across a change.
#ifndef UAVRECON_SIM_SLAM_SORTED_ID_MAP_H_
#define UAVRECON_SIM_SLAM_SORTED_ID_MAP_H_

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace uavrecon::slam {

class SortedIdMap {
 public:
  using value_type = std::pair<int64_t, int>;
  using iterator = std::vector<value_type>::iterator;
  using const_iterator = std::vector<value_type>::const_iterator;

  // The value of `id`, inserted as 0 if absent.
  int& operator[](int64_t id) {
    const iterator it = LowerBound(id);
    if (it != entries_.end() && it->first == id) return it->second;
    return entries_.insert(it, value_type{id, 0})->second;
  }
  // std::out_of_range if absent.
  const int& at(int64_t id) const {
    const const_iterator it = find(id);
    if (it == end()) throw std::out_of_range("SortedIdMap: no id " + std::to_string(id));
    return it->second;
  }
  iterator find(int64_t id) {
    const iterator it = LowerBound(id);
    return it != entries_.end() && it->first == id ? it : entries_.end();
  }
  const_iterator find(int64_t id) const {
    const const_iterator it = std::lower_bound(entries_.begin(), entries_.end(), id, KeyLess);
    return it != entries_.end() && it->first == id ? it : entries_.end();
  }
  size_t count(int64_t id) const { return find(id) != end() ? 1 : 0; }
  // Erases the entry at `it` (which must be valid); returns the one after it.
  iterator erase(const_iterator it) { return entries_.erase(it); }
  // Erases `id`'s entry if there is one; returns how many were erased (0 or 1).
  size_t erase(int64_t id) {
    const iterator it = find(id);
    if (it == end()) return 0;
    entries_.erase(it);
    return 1;
  }

  iterator begin() { return entries_.begin(); }
  iterator end() { return entries_.end(); }
  const_iterator begin() const { return entries_.begin(); }
  const_iterator end() const { return entries_.end(); }
  size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  void clear() { entries_.clear(); }

 private:
  static bool KeyLess(const value_type& entry, int64_t id) { return entry.first < id; }
  iterator LowerBound(int64_t id) { return std::lower_bound(entries_.begin(), entries_.end(), id, KeyLess); }

  std::vector<value_type> entries_;
};

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_SORTED_ID_MAP_H_
