#include "server/planner_link/planner_link_service.h"

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <thread>

namespace uavrecon::server {
namespace {

namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

constexpr char kFullToken[] = "full-token-0123456789";
constexpr char kReadToken[] = "read-token-0123456789";

// PlannerLinkService on a loopback port, with one mission slot "m", a full and a read token.
class PlannerLinkServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    v1::ExternalPlannerSpec rules;
    rules.set_connect_timeout_s(10.0);
    rules.set_answer_timeout_s(10.0);
    slot_ = std::make_shared<PlannerSlot>("m", rules, nullptr);
    auto tokens = auth::TokenTable::Parse(
        std::string(kFullToken) + " full\n" + kReadToken + " read\n", "test");
    ASSERT_TRUE(tokens.ok()) << tokens.status();
    service_ = std::make_unique<PlannerLinkService>(
        std::make_shared<const auth::TokenTable>(*std::move(tokens)),
        [](const std::string& id) -> absl::Status {
          return absl::NotFoundError("no EXTERNAL mission " + id);
        });
    service_->Add(slot_);
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterService(service_.get());
    server_ = builder.BuildAndStart();
    ASSERT_NE(port_, 0);
    stub_ = v1::PlannerLink::NewStub(grpc::CreateChannel("127.0.0.1:" + std::to_string(port_),
                                                         grpc::InsecureChannelCredentials()));
  }
  void TearDown() override {
    slot_->Close({});
    server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  }

  // Opens Connect, sends the attach for `mission`, and returns the stream.
  std::unique_ptr<grpc::ClientReaderWriter<v1::PlannerMessage, v1::MissionMessage>> Attach(
      grpc::ClientContext* context, const std::string& mission, const char* token = kFullToken) {
    if (token != nullptr) context->AddMetadata("authorization", std::string("Bearer ") + token);
    auto stream = stub_->Connect(context);
    v1::PlannerMessage attach;
    attach.mutable_attach()->set_mission(mission);
    attach.mutable_attach()->set_planner_name("test planner");
    stream->Write(attach);
    return stream;
  }

  std::shared_ptr<PlannerSlot> slot_;
  std::unique_ptr<PlannerLinkService> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<v1::PlannerLink::Stub> stub_;
  int port_ = 0;
};

TEST_F(PlannerLinkServiceTest, AMissionAndItsPlannerRunInLockstepOverTheStream) {
  std::thread mission([this] {
    absl::StatusOr<std::string> name = slot_->Open({});
    ASSERT_TRUE(name.ok()) << name.status();
    EXPECT_EQ(*name, "test planner");
    for (int tick = 1; tick <= 3; ++tick) {
      v1::PlannerObservation observation;
      observation.set_tick(tick);
      absl::StatusOr<v1::PlannerAnswer> answer = slot_->Exchange(observation);
      ASSERT_TRUE(answer.ok()) << answer.status();
      EXPECT_EQ(answer->tick(), tick);
    }
    v1::PlannerClosing closing;
    closing.set_state(v1::Mission::SUCCEEDED);
    slot_->Close(closing);
  });
  grpc::ClientContext context;
  auto stream = Attach(&context, "missions/m");
  v1::MissionMessage message;
  int observations = 0;
  bool closed = false;
  while (stream->Read(&message)) {
    if (message.has_observation()) {
      ++observations;
      v1::PlannerMessage reply;
      reply.mutable_answer()->set_tick(message.observation().tick());
      reply.mutable_answer()->mutable_keep_going();
      stream->Write(reply);
    }
    if (message.has_closing()) closed = true;
  }
  mission.join();
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_EQ(observations, 3);
  EXPECT_TRUE(closed);
}

TEST_F(PlannerLinkServiceTest, AttachRefusalsCarryTheirCodes) {
  {
    grpc::ClientContext context;
    auto stream = Attach(&context, "m", /*token=*/nullptr);
    v1::MissionMessage message;
    EXPECT_FALSE(stream->Read(&message));
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::UNAUTHENTICATED);
  }
  {
    grpc::ClientContext context;  // a planner drives a mission: a read token may not
    auto stream = Attach(&context, "m", kReadToken);
    v1::MissionMessage message;
    EXPECT_FALSE(stream->Read(&message));
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::PERMISSION_DENIED);
  }
  {
    grpc::ClientContext context;
    auto stream = Attach(&context, "missions/other");
    v1::MissionMessage message;
    EXPECT_FALSE(stream->Read(&message));
    const grpc::Status status = stream->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_THAT(status.error_message(), HasSubstr("no EXTERNAL mission other"));
  }
  {
    grpc::ClientContext context;
    auto stream = Attach(&context, "a/b");
    v1::MissionMessage message;
    EXPECT_FALSE(stream->Read(&message));
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
}

TEST_F(PlannerLinkServiceTest, APlannerThatLeavesBeforeAnsweringMakesTheMissionsWaitFail) {
  std::thread planner([this] {
    grpc::ClientContext context;
    auto stream = Attach(&context, "m");
    v1::MissionMessage message;
    while (stream->Read(&message) && !message.has_observation()) {
    }
    stream->WritesDone();  // leaves without answering
    stream->Finish();
  });
  ASSERT_TRUE(slot_->Open({}).ok());
  absl::StatusOr<v1::PlannerAnswer> answer = slot_->Exchange({});
  planner.join();
  EXPECT_EQ(answer.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(answer.status().message()), HasSubstr("disconnected"));
}

}  // namespace
}  // namespace uavrecon::server
