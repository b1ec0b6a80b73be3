#include "sim/spec/json.h"

#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "gmock/gmock.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "sim/spec/defaults.h"

namespace uavrecon::spec {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::util::MessageDifferencer;
using ::testing::HasSubstr;
using uavrecon::v1::MissionSpec;

// Sets every field of `message` (recursively) to a random value of its type.
void Randomize(Message* message, std::mt19937_64& rng) {
  const auto* descriptor = message->GetDescriptor();
  const auto* reflection = message->GetReflection();
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* field = descriptor->field(i);
    if (field->is_repeated()) {
      ASSERT_EQ(field->cpp_type(), FieldDescriptor::CPPTYPE_DOUBLE) << "extend Randomize for " << field->full_name();
      reflection->ClearField(message, field);
      const int count = static_cast<int>(rng() % 4);  // an empty list round-trips too
      for (int k = 0; k < count; ++k) reflection->AddDouble(message, field, k % 2 ? 1.0 / 3.0 : unit(rng) * 1e3);
      continue;
    }
    switch (field->cpp_type()) {
      case FieldDescriptor::CPPTYPE_MESSAGE:
        Randomize(reflection->MutableMessage(message, field), rng);
        break;
      case FieldDescriptor::CPPTYPE_DOUBLE: {
        // Mix ordinary values with ones that stress the decimal round trip.
        const double choices[] = {unit(rng) * 1e3, 1.0 / 3.0, 1e-300, -1.7976931348623157e308,
                                  0.1, 4.9406564584124654e-324, unit(rng)};
        reflection->SetDouble(message, field, choices[rng() % std::size(choices)]);
        break;
      }
      case FieldDescriptor::CPPTYPE_INT32:
        reflection->SetInt32(message, field, static_cast<int32_t>(rng()));
        break;
      case FieldDescriptor::CPPTYPE_UINT64:
        reflection->SetUInt64(message, field,
                              rng() % 2 ? std::numeric_limits<uint64_t>::max() : rng());
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        reflection->SetBool(message, field, rng() % 2 == 0);
        break;
      case FieldDescriptor::CPPTYPE_ENUM: {
        const auto* enum_type = field->enum_type();
        reflection->SetEnum(message, field, enum_type->value(rng() % enum_type->value_count()));
        break;
      }
      case FieldDescriptor::CPPTYPE_STRING:
        reflection->SetString(message, field, rng() % 2 ? "quote \" and \\ slash" : "düse 無人機");
        break;
      default:
        FAIL() << "extend Randomize for " << field->full_name();
    }
  }
}

TEST(MissionSpecJsonTest, DefaultRoundTripIsLossless) {
  const MissionSpec original = DefaultMissionSpec();
  absl::StatusOr<std::string> printed = MissionSpecToJson(original);
  ASSERT_TRUE(printed.ok()) << printed.status();
  auto parsed = MissionSpecFromJson(*printed);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  std::string diff;
  MessageDifferencer differencer;
  differencer.ReportDifferencesToString(&diff);
  EXPECT_TRUE(differencer.Compare(original, *parsed)) << diff;
}

TEST(MissionSpecJsonTest, RandomSpecsRoundTripExactly) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    MissionSpec original;
    Randomize(&original, rng);
    absl::StatusOr<std::string> printed = MissionSpecToJson(original);
    ASSERT_TRUE(printed.ok()) << printed.status();
    auto parsed = MissionSpecFromJson(*printed);
    ASSERT_TRUE(parsed.ok()) << parsed.status();
    // Bitwise equality of every double, not approximate.
    EXPECT_EQ(parsed->SerializeAsString(), original.SerializeAsString()) << "trial " << trial;
  }
}

TEST(MissionSpecJsonTest, EmptyObjectGivesDefaults) {
  auto parsed = MissionSpecFromJson("{}");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_TRUE(MessageDifferencer::Equals(*parsed, DefaultMissionSpec()));
}

TEST(MissionSpecJsonTest, NamedFieldsOverrideOnlyThemselves) {
  auto parsed = MissionSpecFromJson(R"({"planner": {"voxel_resolution_m": 0.8}})");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  MissionSpec expected = DefaultMissionSpec();
  expected.mutable_planner()->set_voxel_resolution_m(0.8);
  EXPECT_TRUE(MessageDifferencer::Equals(*parsed, expected));
}

TEST(MissionSpecJsonTest, ZeroAndFalseOverrideNonZeroDefaults) {
  auto parsed = MissionSpecFromJson(
      R"({"scene": {"ground": {"enabled": false}}, "planner": {"dwell_time_s": 0}})");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_FALSE(parsed->scene().ground().enabled());
  EXPECT_EQ(parsed->planner().dwell_time_s(), 0.0);
}

TEST(MissionSpecJsonTest, CamelCaseNamesAndEnumNamesAreAccepted) {
  auto parsed = MissionSpecFromJson(
      R"({"planner": {"voxelResolutionM": 0.6, "strategy": "HELIX"}, "seed": "7"})");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_DOUBLE_EQ(parsed->planner().voxel_resolution_m(), 0.6);
  EXPECT_EQ(parsed->planner().strategy(), uavrecon::v1::HELIX);
  EXPECT_EQ(parsed->seed(), 7u);
}

TEST(MissionSpecJsonTest, NullKeepsTheDefault) {
  auto parsed = MissionSpecFromJson(R"({"planner": {"voxel_resolution_m": null}})");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_DOUBLE_EQ(parsed->planner().voxel_resolution_m(), 0.4);
}

TEST(MissionSpecJsonTest, EveryUnknownFieldIsNamedWithItsPath) {
  auto parsed = MissionSpecFromJson(
      R"({"planer": {}, "planner": {"voxel_res": 1, "crop_box": {"margin": 2}}})");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
  const std::string message(parsed.status().message());
  EXPECT_THAT(message, HasSubstr("planer is not a field of uavrecon.v1.MissionSpec"));
  EXPECT_THAT(message, HasSubstr("planner.voxel_res is not a field of uavrecon.v1.PlannerSpec"));
  EXPECT_THAT(message, HasSubstr("planner.crop_box.margin is not a field"));
}

TEST(MissionSpecJsonTest, WrongTypeNamesTheField) {
  auto parsed = MissionSpecFromJson(R"({"planner": {"voxel_resolution_m": "wide"}})");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(parsed.status().message()), HasSubstr("voxel_resolution_m"));
}

TEST(MissionSpecJsonTest, ScalarWhereObjectExpectedNamesTheField) {
  auto parsed = MissionSpecFromJson(R"({"planner": 3})");
  ASSERT_FALSE(parsed.ok());
  EXPECT_THAT(std::string(parsed.status().message()),
              HasSubstr("planner must be a JSON object, got number"));
}

TEST(MissionSpecJsonTest, UnknownEnumNameIsAnError) {
  auto parsed = MissionSpecFromJson(R"({"planner": {"strategy": "SPIRAL"}})");
  ASSERT_FALSE(parsed.ok());
  EXPECT_THAT(std::string(parsed.status().message()), HasSubstr("strategy"));
}

TEST(MissionSpecJsonTest, TruncatedJsonGivesTheByteOffset) {
  auto parsed = MissionSpecFromJson(R"({"planner": {"voxel_resolution_m": 0.)");
  ASSERT_FALSE(parsed.ok());
  EXPECT_THAT(std::string(parsed.status().message()), HasSubstr("not valid JSON at byte"));
}

TEST(MissionSpecJsonTest, EmptyAndBlankInputAreErrors) {
  for (const char* text : {"", "  \n\t"}) {
    auto parsed = MissionSpecFromJson(text);
    ASSERT_FALSE(parsed.ok());
    EXPECT_THAT(std::string(parsed.status().message()), HasSubstr("spec is empty"));
  }
}

TEST(MissionSpecJsonTest, NonObjectTopLevelIsAnError) {
  for (const char* text : {"[]", "42", "\"spec\"", "null", "true"}) {
    auto parsed = MissionSpecFromJson(text);
    ASSERT_FALSE(parsed.ok()) << text;
    EXPECT_THAT(std::string(parsed.status().message()), HasSubstr("must be a JSON object"));
  }
}

// Issue 22: 100k levels of arrays in a field's value overflowed the stack (a recursive copy
// of the parsed document) and crashed the server.
TEST(MissionSpecJsonTest, DeepNestingIsRefusedNotACrash) {
  const std::string deep = "{\"display_name\":" + std::string(100000, '[') + std::string(100000, ']') + "}";
  auto parsed = MissionSpecFromJson(deep);
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(parsed.status().message()), HasSubstr("deeper than 64 levels"));
  // Ordinary nesting is far below the limit.
  EXPECT_TRUE(MissionSpecFromJson(R"({"scene": {"object": {"cylinder": {"radius_m": 2}}}})").ok());
}

TEST(MissionSpecJsonTest, AKeyGivenTwiceIsAnErrorNotTheLastOneSilently) {
  auto parsed = MissionSpecFromJson(R"({"seed": 1, "planner": {"strategy": "HELIX"}, "seed": 2})");
  ASSERT_FALSE(parsed.ok());
  EXPECT_THAT(std::string(parsed.status().message()), HasSubstr("the key 'seed' twice"));
  auto nested = MissionSpecFromJson(R"({"planner": {"strategy": "HELIX", "strategy": "DENSITY_NBV"}})");
  ASSERT_FALSE(nested.ok());
  EXPECT_THAT(std::string(nested.status().message()), HasSubstr("'strategy' twice"));
  // The same key in two different objects is fine.
  EXPECT_TRUE(MissionSpecFromJson(R"({"camera": {"width_px": 320}, "slam": {}, "eval": {}})").ok());
}

TEST(MissionSpecJsonTest, InvalidUtf8IsAnInputError) {
  auto parsed = MissionSpecFromJson("{\"display_name\": \"caf\xC3\x28\"}");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(MissionSpecJsonTest, MissingFileIsNotFound) {
  auto parsed = LoadMissionSpecFile("/nonexistent/uavrecon/spec.json");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(parsed.status().message()), HasSubstr("/nonexistent/uavrecon/spec.json"));
}

TEST(MissionSpecJsonTest, FileErrorsNameTheFile) {
  const std::string path = ::testing::TempDir() + "/bad_spec.json";
  std::ofstream(path) << "{\"seed\": ";
  auto parsed = LoadMissionSpecFile(path);
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(parsed.status().message()), HasSubstr(path + ": "));
  std::remove(path.c_str());
}

}  // namespace
}  // namespace uavrecon::spec
