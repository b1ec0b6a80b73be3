// Fuzz-style robustness: thousands of random mutations of a valid spec go through load and
// validate. Nothing may crash, and every refusal must say something.
#include <random>
#include <string>

#include "gtest/gtest.h"
#include "sim/spec/defaults.h"
#include "sim/spec/json.h"
#include "sim/spec/validate.h"

namespace uavrecon::spec {
namespace {

// One random edit: byte flips, deletions, insertions of JSON-significant characters,
// truncation, or replacing a number with an extreme or mistyped token.
std::string Mutate(const std::string& text, std::mt19937& rng) {
  std::string out = text;
  static const std::string kTokens[] = {
      "{", "}", "[", "]", ",", ":", "\"", "null", "true", "-", "1e400", "-0", "\"NaN\"",
      "\"Infinity\"", "[1,2]", "{}", "\"\\u0000\"", "99999999999999999999", "\"x\"", "0.0"};
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && !out.empty(); ++e) {
    const size_t at = rng() % out.size();
    switch (rng() % 6) {
      case 0:
        out[at] = static_cast<char>(rng() % 256);
        break;
      case 1:
        out.erase(at, 1 + rng() % 8);
        break;
      case 2:
        out.insert(at, kTokens[rng() % std::size(kTokens)]);
        break;
      case 3:
        out.resize(at);
        break;
      default: {
        // Replace the number that starts at or after `at` with a token.
        const size_t start = out.find_first_of("-0123456789", at);
        if (start == std::string::npos) break;
        const size_t end = out.find_first_not_of("-+.0123456789eE", start);
        out.replace(start, (end == std::string::npos ? out.size() : end) - start,
                    kTokens[rng() % std::size(kTokens)]);
        break;
      }
    }
  }
  return out;
}

TEST(SpecFuzzTest, RandomMutationsNeverCrashAndAlwaysExplain) {
  absl::StatusOr<std::string> printed = MissionSpecToJson(DefaultMissionSpec());
  ASSERT_TRUE(printed.ok()) << printed.status();
  const std::string valid = *printed;
  std::mt19937 rng(20261214);
  int parsed = 0, invalid = 0, rejected = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const std::string mutated = Mutate(valid, rng);
    auto spec = MissionSpecFromJson(mutated);
    if (!spec.ok()) {
      ++rejected;
      EXPECT_EQ(spec.status().code(), absl::StatusCode::kInvalidArgument);
      EXPECT_FALSE(spec.status().message().empty());
      continue;
    }
    ++parsed;
    for (const auto& problem : FindSpecProblems(*spec)) {
      EXPECT_FALSE(problem.field_path.empty());
      EXPECT_EQ(problem.message.rfind(problem.field_path, 0), 0u) << problem.message;
    }
    if (!ValidateMissionSpec(*spec).ok()) ++invalid;
  }
  // The mutations must exercise all three outcomes, or the test is not testing anything.
  EXPECT_GT(rejected, 500);
  EXPECT_GT(parsed, 100);
  EXPECT_GT(invalid, 20);
  RecordProperty("rejected", rejected);
  RecordProperty("parsed", parsed);
  RecordProperty("invalid", invalid);
}

}  // namespace
}  // namespace uavrecon::spec
