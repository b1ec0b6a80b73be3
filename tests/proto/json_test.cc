#include "proto/json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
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
  google::protobuf::Timestamp far_future;
  far_future.set_seconds(int64_t{1} << 40);  // past the year 9999
  absl::StatusOr<std::string> timestamp = MessageToJson(far_future, JsonStyle::kDocument);
  EXPECT_EQ(timestamp.status().code(), absl::StatusCode::kInternal);
  EXPECT_THAT(timestamp.status().message(), HasSubstr("cannot print google.protobuf.Timestamp as JSON"));
}

TEST(CheckJsonDepthTest, CountsNestingOutsideStringsOnly) {
  EXPECT_TRUE(CheckJsonDepth(R"({"a": [1, {"b": []}]})", "x").ok());
  EXPECT_TRUE(CheckJsonDepth(std::string(64, '[') + std::string(64, ']'), "x").ok());
  const absl::Status deep = CheckJsonDepth(std::string(65, '[') + std::string(65, ']'), "body");
  EXPECT_EQ(deep.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(deep.message()), HasSubstr("body nests objects and arrays deeper than 64 levels (at byte 64)"));
  // Brackets in strings, and escaped quotes that do not end them, are not nesting.
  EXPECT_TRUE(CheckJsonDepth(absl::StrCat(R"({"s": ")", std::string(1000, '['), R"(\" [[[ "})"), "x").ok());
  EXPECT_FALSE(CheckJsonDepth(R"({"s": "\\"})" + std::string(70, '{'), "x").ok());  // "\\" ends the string
}

TEST(CheckJsonDepthTest, ADeepDocumentOfAMegabyteIsRefusedAtItsLimit) {
  const std::string text = absl::StrCat(R"({"display_name":)", std::string(500000, '['), std::string(500000, ']'), "}");
  const absl::Status status = CheckJsonDepth(text, "spec");
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  // The object is level 1, so the 64th '[' (byte 16 + 63) is the 65th level.
  EXPECT_THAT(std::string(status.message()), HasSubstr("at byte 79"));
}

}  // namespace
}  // namespace uavrecon::proto
