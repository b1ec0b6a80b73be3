#include "storage/list_query.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace uavrecon::storage {
namespace {
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

TEST(ParseMissionFilterTest, EmptyMatchesEverything) {
  auto filter = ParseMissionFilter("  ");
  ASSERT_TRUE(filter.ok());
  EXPECT_FALSE(filter->state.has_value());
  EXPECT_TRUE(filter->labels.empty());
}

TEST(ParseMissionFilterTest, StateAndLabels) {
  auto filter = ParseMissionFilter("state=RUNNING AND labels.sweep=abc AND labels.seed = 3");
  ASSERT_TRUE(filter.ok()) << filter.status();
  EXPECT_EQ(filter->state, v1::Mission::RUNNING);
  EXPECT_EQ(filter->labels.at("sweep"), "abc");
  EXPECT_EQ(filter->labels.at("seed"), "3");
}

TEST(ParseMissionFilterTest, BadTermsAreNamed) {
  EXPECT_THAT(ParseMissionFilter("state=FLYING").status().message(), HasSubstr("FLYING"));
  EXPECT_THAT(ParseMissionFilter("owner=bob").status().message(), HasSubstr("owner"));
  EXPECT_THAT(ParseMissionFilter("state").status().message(), HasSubstr("'state'"));
  EXPECT_EQ(ParseMissionFilter("labels.=x").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(PageTokenTest, RoundTripsAndIsBoundToTheFilter) {
  const std::string token = EncodePageToken(42, "state=SUCCEEDED");
  auto row = DecodePageToken(token, "state=SUCCEEDED");
  ASSERT_TRUE(row.ok());
  EXPECT_EQ(*row, 42);
  EXPECT_THAT(DecodePageToken(token, "").status().message(), HasSubstr("different filter"));
}

TEST(PageTokenTest, GarbageIsInvalidArgument) {
  for (const char* token : {"not-base64!!", "djE6eDox", "YWJj", ""}) {
    EXPECT_EQ(DecodePageToken(token, "").status().code(), absl::StatusCode::kInvalidArgument) << token;
  }
}

}  // namespace
}  // namespace uavrecon::storage
