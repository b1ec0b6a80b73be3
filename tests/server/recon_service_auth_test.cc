// Bearer tokens and TLS on the gRPC face (issue 22, finding 9). Servers on 127.0.0.1 with a
// `read` and a `full` token; the TLS one with the test certificate of tests/server/auth.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "tests/server/server_test_support.h"

namespace uavrecon::server {
namespace {
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

constexpr const char* kReadToken = "read-token-0123456789";
constexpr const char* kFullToken = "full-token-0123456789";
const std::filesystem::path kTlsData = UAVRECON_TLS_TESTDATA;

std::shared_ptr<const auth::TokenTable> Tokens() {
  auto table =
      auth::TokenTable::Parse(absl::StrCat(kReadToken, " read\n", kFullToken, " full\n"), "test");
  EXPECT_TRUE(table.ok()) << table.status();
  return std::make_shared<const auth::TokenTable>(*std::move(table));
}

std::unique_ptr<grpc::ClientContext> WithToken(const char* token) {
  std::unique_ptr<grpc::ClientContext> context = testing::Deadline();
  if (token != nullptr) context->AddMetadata("authorization", absl::StrCat("Bearer ", token));
  return context;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class ReconServiceAuthTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ServerOptions options;
    options.data_dir = testing::FreshDir("") / "data";
    options.workers = 1;
    options.tokens = Tokens();
    running_ = testing::StartServer(options);
    ASSERT_NE(running_.server, nullptr);
  }
  grpc::Status List(const char* token) {
    v1::ListMissionsResponse response;
    return running_.stub->ListMissions(WithToken(token).get(), v1::ListMissionsRequest(),
                                       &response);
  }
  grpc::Status Create(const char* token, const std::string& id) {
    v1::CreateMissionRequest request;
    *request.mutable_mission()->mutable_spec() = testing::ShortSpec(600.0);
    request.set_mission_id(id);
    v1::Mission mission;
    return running_.stub->CreateMission(WithToken(token).get(), request, &mission);
  }

  testing::RunningServer running_;
};

TEST_F(ReconServiceAuthTest, CallsWithoutAKnownTokenAreUnauthenticated) {
  for (const char* token : {static_cast<const char*>(nullptr), "unknown-token-0123456789"}) {
    const grpc::Status listed = List(token);
    EXPECT_EQ(listed.error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_THAT(listed.error_message(), HasSubstr("bearer token"));
    EXPECT_EQ(Create(token, "m").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  }
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  v1::WatchMissionRequest watch;
  watch.set_name("missions/m");
  v1::MissionEvent event;
  auto reader = running_.stub->WatchMission(&context, watch);
  EXPECT_FALSE(reader->Read(&event));
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::UNAUTHENTICATED);
  const testing::Download download = testing::Fetch(*running_.stub, "missions/m", v1::CLOUD_PLY);
  EXPECT_EQ(download.status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
}

TEST_F(ReconServiceAuthTest, AReadTokenReadsAndAFullTokenAlsoChanges) {
  EXPECT_TRUE(List(kReadToken).ok());
  const grpc::Status refused = Create(kReadToken, "m");
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(refused.error_message(), HasSubstr("'full' token"));
  ASSERT_TRUE(Create(kFullToken, "m").ok());
  v1::Mission mission;
  v1::GetMissionRequest get;
  get.set_name("missions/m");
  EXPECT_TRUE(running_.stub->GetMission(WithToken(kReadToken).get(), get, &mission).ok());
  v1::CancelMissionRequest cancel;
  cancel.set_name("missions/m");
  EXPECT_EQ(
      running_.stub->CancelMission(WithToken(kReadToken).get(), cancel, &mission).error_code(),
      grpc::StatusCode::PERMISSION_DENIED);
  v1::DeleteMissionRequest remove;
  remove.set_name("missions/m");
  v1::DeleteMissionResponse removed;
  EXPECT_EQ(
      running_.stub->DeleteMission(WithToken(kReadToken).get(), remove, &removed).error_code(),
      grpc::StatusCode::PERMISSION_DENIED);
  v1::ImportMissionRequest import;
  import.set_mission_id("made-up");
  EXPECT_EQ(
      running_.stub->ImportMission(WithToken(kReadToken).get(), import, &mission).error_code(),
      grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_TRUE(running_.stub->CancelMission(WithToken(kFullToken).get(), cancel, &mission).ok());
}

TEST(ReconServerExposureTest, AnAddressOtherMachinesReachNeedsTokensOrInsecure) {
  ServerOptions options;
  options.grpc_address = "0.0.0.0:50051";
  const absl::Status refused = ValidateServerOptions(options);
  EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.message(),
              HasSubstr("grpc_address '0.0.0.0:50051' is reachable from other machines"));
  options.insecure = true;
  EXPECT_TRUE(ValidateServerOptions(options).ok());
  options.insecure = false;
  options.tokens = Tokens();
  EXPECT_TRUE(ValidateServerOptions(options).ok());
  options.tls = {kTlsData / "server_cert.pem", kTlsData / "other_key.pem"};
  EXPECT_THAT(ValidateServerOptions(options).message(),
              HasSubstr("does not match the certificate"));
}

TEST(ReconServerTlsTest, ServesOverTlsAndRefusesPlaintext) {
  ServerOptions options;
  options.data_dir = testing::FreshDir("") / "data";
  options.workers = 1;
  options.tls = {kTlsData / "server_cert.pem", kTlsData / "server_key.pem"};
  testing::RunningServer running = testing::StartServer(options);
  ASSERT_NE(running.server, nullptr);
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = ReadFile(kTlsData / "server_cert.pem");
  auto stub = v1::ReconService::NewStub(grpc::CreateChannel(
      absl::StrCat("localhost:", running.server->port()), grpc::SslCredentials(ssl)));
  v1::ListMissionsResponse response;
  const grpc::Status over_tls =
      stub->ListMissions(testing::Deadline().get(), v1::ListMissionsRequest(), &response);
  EXPECT_TRUE(over_tls.ok()) << over_tls.error_message();
  // running.stub is a plaintext channel.
  EXPECT_EQ(
      running.stub->ListMissions(testing::Deadline(5).get(), v1::ListMissionsRequest(), &response)
          .error_code(),
      grpc::StatusCode::UNAVAILABLE);
}

}  // namespace
}  // namespace uavrecon::server
