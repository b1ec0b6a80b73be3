#include "proto/json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "google/protobuf/any.pb.h"
#include "google/protobuf/timestamp.pb.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::proto {
namespace {
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

TEST(MessageToJsonTest, CompactIsOneLineWithProtoNamesAndNoDefaults) {
  v1::MissionSummary summary;
  summary.set_nbv_count(12);
  summary.set_sim_time_s(1.5);
  absl::StatusOr<std::string> json = MessageToJson(summary);
  ASSERT_TRUE(json.ok()) << json.status();
  EXPECT_EQ(*json, R"({"sim_time_s":1.5,"nbv_count":12})");
}

TEST(MessageToJsonTest, DocumentIsIndentedAndPrintsDefaults) {
  v1::MissionSummary summary;
  summary.set_nbv_count(12);
  absl::StatusOr<std::string> json = MessageToJson(summary, JsonStyle::kDocument);
  ASSERT_TRUE(json.ok()) << json.status();
  EXPECT_THAT(*json, HasSubstr("\n \"nbv_count\": 12"));
  EXPECT_THAT(*json, HasSubstr("\"recall\": 0"));  // a default, printed
}

// The errors that every caller used to drop: protobuf refuses to print these.
TEST(MessageToJsonTest, WhatProtobufCannotPrintIsAnErrorNamingTheType) {
  google::protobuf::Any unknown;
  unknown.set_type_url("type.googleapis.com/uavrecon.v1.NoSuchMessage");
  absl::StatusOr<std::string> any = MessageToJson(unknown);
  EXPECT_EQ(any.status().code(), absl::StatusCode::kInternal);
  EXPECT_THAT(any.status().message(), HasSubstr("cannot print google.protobuf.Any as JSON"));

  google::protobuf::Timestamp far_future;
  far_future.set_seconds(int64_t{1} << 40);  // past the year 9999
  absl::StatusOr<std::string> timestamp = MessageToJson(far_future, JsonStyle::kDocument);
  EXPECT_EQ(timestamp.status().code(), absl::StatusCode::kInternal);
  EXPECT_THAT(timestamp.status().message(), HasSubstr("google.protobuf.Timestamp"));
}

}  // namespace
}  // namespace uavrecon::proto
