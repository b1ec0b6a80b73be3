// One check for the mission tests that compare two runs byte for byte: every result file a
// mission writes (result_files.h) but the summary, whose wall-clock fields differ.
#ifndef UAVRECON_TESTS_SIM_MISSION_EXPECT_SAME_RESULTS_H_
#define UAVRECON_TESTS_SIM_MISSION_EXPECT_SAME_RESULTS_H_

#include <gtest/gtest.h>

#include "sim/mission/mission_result.h"
#include "sim/mission/result_files.h"

namespace uavrecon::mission {

// EXPECTs that `b` writes the same cloud, trajectories, metrics, NBVs, dense cloud and mesh
// as `a`.
inline void ExpectSameResultFiles(const MissionResult& a, const MissionResult& b) {
  EXPECT_EQ(PlyBytes(b.cloud), PlyBytes(a.cloud));
  EXPECT_EQ(TumBytes(b.true_trajectory), TumBytes(a.true_trajectory));
  EXPECT_EQ(TumBytes(b.estimated_trajectory), TumBytes(a.estimated_trajectory));
  EXPECT_EQ(MetricsCsvBytes(b.metrics), MetricsCsvBytes(a.metrics));
  EXPECT_EQ(NbvsCsvBytes(b.nbv_plans), NbvsCsvBytes(a.nbv_plans));
  EXPECT_EQ(DenseCloudPlyBytes(b.dense_cloud), DenseCloudPlyBytes(a.dense_cloud));
  EXPECT_EQ(MeshPlyBytes(b.dense_mesh), MeshPlyBytes(a.dense_mesh));
}

}  // namespace uavrecon::mission

#endif  // UAVRECON_TESTS_SIM_MISSION_EXPECT_SAME_RESULTS_H_
