#include "sim/dense/speckle_filter.h"

#include <algorithm>
#include <cstdlib>
#include <utility>
#include <vector>

#include "base/check.h"

namespace uavrecon::dense {
namespace {

// A run: pixels [x_begin, x_end) of one row, each joined to the next, in a union-find forest.
struct Run {
  int x_begin, x_end;
  int parent;  // a run's own index when it is a root
  int pixels;  // at a root: the pixels of its whole blob
};

class Blobs {
 public:
  explicit Blobs(std::vector<Run>* runs) : runs_(*runs) {}

  int Root(int i) {
    while (runs_[i].parent != i) {
      runs_[i].parent = runs_[runs_[i].parent].parent;  // path halving
      i = runs_[i].parent;
    }
    return i;
  }

  void Join(int a, int b) {
    a = Root(a);
    b = Root(b);
    if (a == b) return;
    if (runs_[a].pixels < runs_[b].pixels) std::swap(a, b);
    runs_[b].parent = a;
    runs_[a].pixels += runs_[b].pixels;
  }

 private:
  std::vector<Run>& runs_;
};

// Appends the runs of `row` (maximal stretches of pixels other than `none` whose horizontal
// neighbours differ by at most `max_difference`).
void AppendRuns(const int16_t* row, int width, int16_t none, int max_difference, std::vector<Run>* runs) {
  int x = 0;
  while (x < width) {
    if (row[x] == none) {
      ++x;
      continue;
    }
    const int begin = x++;
    while (x < width && row[x] != none && std::abs(row[x] - row[x - 1]) <= max_difference) ++x;
    const int index = static_cast<int>(runs->size());
    runs->push_back(Run{begin, x, index, x - begin});
  }
}

// Joins each run of the row below ([below_begin, below_end)) to each run of the row above
// ([above_begin, above_end)) that it touches through a pair of vertical neighbours within
// `max_difference`. Runs of a row are in x order, so one sweep finds every overlap.
void JoinRows(const int16_t* above, const int16_t* below, int above_begin, int above_end, int below_begin,
              int below_end, int max_difference, std::vector<Run>* runs, Blobs* blobs) {
  int a = above_begin, b = below_begin;
  while (a < above_end && b < below_end) {
    const Run& ra = (*runs)[a];
    const Run& rb = (*runs)[b];
    const int lo = std::max(ra.x_begin, rb.x_begin), hi = std::min(ra.x_end, rb.x_end);
    for (int x = lo; x < hi; ++x) {
      if (std::abs(above[x] - below[x]) <= max_difference) {
        blobs->Join(a, b);
        break;
      }
    }
    if (ra.x_end < rb.x_end) {
      ++a;
    } else {
      ++b;
    }
  }
}

}  // namespace

void FilterSpeckles(int16_t no_disparity, int max_speckle_size_px, int max_difference, cv::Mat* disparity) {
  UAVRECON_CHECK(disparity->type() == CV_16SC1);
  UAVRECON_CHECK(max_speckle_size_px >= 0 && max_difference >= 0);
  const int width = disparity->cols, height = disparity->rows;
  std::vector<Run> runs;
  runs.reserve(static_cast<size_t>(height) * 8);
  std::vector<int> row_begin(height + 1);
  Blobs blobs(&runs);
  for (int y = 0; y < height; ++y) {
    row_begin[y] = static_cast<int>(runs.size());
    AppendRuns(disparity->ptr<int16_t>(y), width, no_disparity, max_difference, &runs);
    if (y > 0) {
      JoinRows(disparity->ptr<int16_t>(y - 1), disparity->ptr<int16_t>(y), row_begin[y - 1], row_begin[y],
               row_begin[y], static_cast<int>(runs.size()), max_difference, &runs, &blobs);
    }
  }
  row_begin[height] = static_cast<int>(runs.size());
  for (int y = 0; y < height; ++y) {
    int16_t* row = disparity->ptr<int16_t>(y);
    for (int i = row_begin[y]; i < row_begin[y + 1]; ++i) {
      if (runs[blobs.Root(i)].pixels > max_speckle_size_px) continue;
      for (int x = runs[i].x_begin; x < runs[i].x_end; ++x) row[x] = no_disparity;
    }
  }
}

}  // namespace uavrecon::dense
