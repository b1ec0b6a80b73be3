#include "client/health_command.h"

#include <future>
#include <iostream>
#include <vector>

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include "client/exit_codes.h"
#include "client/remote_connection.h"

namespace uavrecon::client {
namespace {

// grpc.health.v1 is two one-field messages; Debian ships no C++ stubs for it, so the request and
// reply are encoded here by hand (protobuf wire format): HealthCheckRequest{service = 1} is
// field 1, wire type 2 (tag 0x0a), a varint length, the bytes; the reply is field 1 as a varint
// (tag 0x08).
std::string HealthCheckRequestBytes(const std::string& service) {
  std::string bytes;
  if (service.empty()) return bytes;
  bytes.push_back('\x0a');
  for (size_t length = service.size();; length >>= 7) {
    if (length < 0x80) {
      bytes.push_back(static_cast<char>(length));
      break;
    }
    bytes.push_back(static_cast<char>((length & 0x7f) | 0x80));
  }
  return bytes + service;
}

const char* ServingStatusName(int status) {
  switch (status) {
    case 0: return "UNKNOWN";
    case 1: return "SERVING";
    case 2: return "NOT_SERVING";
    case 3: return "SERVICE_UNKNOWN";
    default: return "not a health reply";
  }
}

}  // namespace

int ServingStatusFromResponseBytes(const std::string& bytes) {
  if (bytes.empty()) return 0;  // every field at its default: UNKNOWN
  if (bytes.size() != 2 || bytes[0] != '\x08' || (bytes[1] & 0x80) != 0) return -1;
  return bytes[1];
}

void AddHealthCommand(CLI::App& app, int* exit_code) {
  struct Options {
    RemoteOptions remote;
    std::string service;
  };
  auto options = std::make_shared<Options>();
  options->remote.timeout_s = 5.0;
  CLI::App* command = app.add_subcommand("health", "Ask a uavrecon-server whether it is serving (exit 0 when it is)");
  AddRemoteOptions(command, &options->remote);
  command->add_option("--service", options->service, "Service name to ask about (default: the whole server)");
  command->callback([options, exit_code] {
    const std::string address = ServerAddress(options->remote);
    grpc::GenericStub stub(OpenChannel(options->remote));
    grpc::Slice slice(HealthCheckRequestBytes(options->service));
    grpc::ByteBuffer request(&slice, 1);
    grpc::ByteBuffer response;
    std::promise<grpc::Status> done;
    auto context = UnaryContext(options->remote);
    stub.UnaryCall(context.get(), "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request, &response,
                   [&done](grpc::Status status) { done.set_value(std::move(status)); });
    const grpc::Status status = done.get_future().get();
    if (!status.ok()) {
      std::cerr << "uavrecon: health of " << address << ": " << status.error_message() << "\n";
      *exit_code = kExitServerUnreachable;
      return;
    }
    std::vector<grpc::Slice> slices;
    std::string bytes;
    if (response.Dump(&slices).ok()) {
      for (const grpc::Slice& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
    }
    const int serving = ServingStatusFromResponseBytes(bytes);
    if (options->remote.json) {
      std::cout << "{\"server\":\"" << address << "\",\"status\":\"" << ServingStatusName(serving) << "\"}\n";
    } else {
      std::cout << address << ": " << ServingStatusName(serving) << "\n";
    }
    *exit_code = serving == 1 ? kExitOk : kExitServerUnreachable;
  });
}

}  // namespace uavrecon::client
