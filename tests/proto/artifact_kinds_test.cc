#include "proto/artifact_kinds.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace uavrecon::proto {
namespace {
namespace v1 = ::uavrecon::v1;

// A kind added to service.proto without a file name here would be refused by the store and
// missing from result folders: every kind but UNSPECIFIED has exactly one, distinct name.
TEST(ArtifactKindsTest, EveryKindOfTheProtoHasOneFileName) {
  const google::protobuf::EnumDescriptor* kinds = v1::ArtifactKind_descriptor();
  std::set<std::string> names;
  int with_file = 0;
  for (int i = 0; i < kinds->value_count(); ++i) {
    const auto kind = static_cast<v1::ArtifactKind>(kinds->value(i)->number());
    const std::string name = ArtifactFileName(kind);
    if (kind == v1::ARTIFACT_KIND_UNSPECIFIED) {
      EXPECT_EQ(name, "");
      continue;
    }
    EXPECT_NE(name, "") << kinds->value(i)->name();
    EXPECT_TRUE(names.insert(name).second) << name << " is used twice";
    EXPECT_EQ(ArtifactKindOfFileName(name), kind) << name;
    ++with_file;
  }
  EXPECT_EQ(static_cast<int>(ArtifactFiles().size()), with_file);
}

TEST(ArtifactKindsTest, TheNamesResultFoldersAndTheStoreUse) {
  EXPECT_EQ(ArtifactFileName(v1::CLOUD_PLY), "cloud.ply");
  EXPECT_EQ(ArtifactFileName(v1::TRAJECTORY_ESTIMATED_TUM), "trajectory_est.tum");
  EXPECT_EQ(ArtifactFileName(static_cast<v1::ArtifactKind>(99)), "");
  EXPECT_EQ(ArtifactFiles().front().kind, v1::CLOUD_PLY);  // the order of a result folder
  EXPECT_EQ(ArtifactFiles().back().kind, v1::SUMMARY_JSON);
  EXPECT_EQ(ArtifactKindOfFileName("CLOUD.PLY"), std::nullopt);
  EXPECT_EQ(ArtifactKindOfFileName("cloud"), std::nullopt);
  EXPECT_EQ(ArtifactKindOfFileName(""), std::nullopt);
  EXPECT_EQ(ArtifactFileNameList(),
            "cloud.ply, trajectory_true.tum, trajectory_est.tum, metrics.csv, nbvs.csv, dense_cloud.ply, mesh.ply, "
            "summary.json");
}

}  // namespace
}  // namespace uavrecon::proto
