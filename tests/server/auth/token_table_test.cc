// TokenTable (server/auth/token_table.h): the tokens file, and what each role may do.
#include "server/auth/token_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

namespace uavrecon::server::auth {
namespace {
using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kReadToken = "read-token-0123456789";
constexpr const char* kFullToken = "full-token-0123456789";

TokenTable Table() {
  absl::StatusOr<TokenTable> table = TokenTable::Parse(
      "# lab tokens\n"
      "\n"
      "read-token-0123456789   read   # the dashboard\r\n"
      "\tfull-token-0123456789 full\n",
      "tokens.txt");
  EXPECT_TRUE(table.ok()) << table.status();
  return *std::move(table);
}

TEST(TokenTableTest, ParsesTokensRolesCommentsAndBlankLines) { EXPECT_EQ(Table().size(), 2u); }

TEST(TokenTableTest, ReadTokensReadAndFullTokensDoEverything) {
  const TokenTable table = Table();
  EXPECT_TRUE(table.Authorize(std::string("Bearer ") + kReadToken, Access::kRead).ok());
  EXPECT_EQ(table.Authorize(std::string("Bearer ") + kReadToken, Access::kFull).code(),
            absl::StatusCode::kPermissionDenied);
  EXPECT_TRUE(table.Authorize(std::string("Bearer ") + kFullToken, Access::kRead).ok());
  EXPECT_TRUE(table.Authorize(std::string("Bearer ") + kFullToken, Access::kFull).ok());
  EXPECT_TRUE(table.Authorize(std::string("bearer  ") + kFullToken + " ", Access::kFull)
                  .ok());  // RFC 7235: case-insensitive scheme
}

TEST(TokenTableTest, MissingMalformedAndUnknownCredentialsAreUnauthenticated) {
  const TokenTable table = Table();
  for (const std::string& credential :
       {std::string(""), std::string("Bearer"), std::string("Bearer "),
        std::string("Basic ") + kFullToken, std::string(kFullToken),
        std::string("Bearer ") + kFullToken + "x", std::string("Bearer full-token-012345678")}) {
    const absl::Status status = table.Authorize(credential, Access::kRead);
    EXPECT_EQ(status.code(), absl::StatusCode::kUnauthenticated) << credential;
    EXPECT_THAT(status.message(), Not(HasSubstr("full-token")))
        << "a message must not echo the token";
  }
}

TEST(TokenTableTest, RefusesMalformedFilesNamingTheLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"# only a comment\n", "tokens.txt: no tokens"},
      {"", "tokens.txt: no tokens"},
      {"read-token-0123456789 read\nshort read\n",
       "tokens.txt:2: a token must have 16 to 512 characters"},
      {"read-token-0123456789 admin\n", "tokens.txt:1: role 'admin' is not read or full"},
      {"read-token-0123456789\n", "tokens.txt:1: expected 'TOKEN ROLE', found 1 fields"},
      {"read-token-0123456789 read extra\n", "tokens.txt:1: expected 'TOKEN ROLE', found 3 fields"},
      {"read-token-01234567\"9 read\n", "tokens.txt:1: a token may hold only"},
      {"read-token-0123456789 read\n\nread-token-0123456789 full\n",
       "tokens.txt:3: this token is listed twice"},
  };
  for (const auto& [text, message] : cases) {
    absl::StatusOr<TokenTable> table = TokenTable::Parse(text, "tokens.txt");
    ASSERT_FALSE(table.ok()) << text;
    EXPECT_EQ(table.status().code(), absl::StatusCode::kInvalidArgument) << text;
    EXPECT_THAT(table.status().message(), HasSubstr(message)) << text;
  }
  EXPECT_TRUE(TokenTable::Parse(std::string(512, 'a') + " read", "t").ok());
  EXPECT_FALSE(TokenTable::Parse(std::string(513, 'a') + " read", "t").ok());
}

TEST(TokenTableTest, LoadsAFileAndReportsAMissingOne) {
  const std::string path = ::testing::TempDir() + "/token_table_test_tokens.txt";
  std::ofstream(path) << kFullToken << " full\n";
  absl::StatusOr<TokenTable> table = TokenTable::Load(path);
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_TRUE(table->Authorize(std::string("Bearer ") + kFullToken, Access::kFull).ok());
  absl::StatusOr<TokenTable> missing = TokenTable::Load(path + ".absent");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.status().message(), HasSubstr("token_table_test_tokens.txt.absent"));
}

}  // namespace
}  // namespace uavrecon::server::auth
