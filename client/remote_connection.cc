#include "client/remote_connection.h"

#include <grpcpp/support/client_interceptor.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "proto/digest.h"
#include "client/exit_codes.h"

namespace uavrecon::client {

void AddRemoteOptions(CLI::App* command, RemoteOptions* options) {
  command->add_option("--server", options->server,
                      "Server address host:port (default: $UAVRECON_SERVER, else 127.0.0.1:50051)");
  command->add_option("--timeout", options->timeout_s, "Deadline of each call in seconds")
      ->check(CLI::PositiveNumber)->capture_default_str();
  command->add_flag("--json", options->json, "Print JSON on stdout instead of a table");
  command
      ->add_option(
          "--token", options->token,
          "Bearer token for a server started with --auth-tokens (default: $UAVRECON_TOKEN, which "
          "keeps it out of the process list)")
      ->envname("UAVRECON_TOKEN");
  command
      ->add_option("--tls-ca", options->tls_ca,
                   "PEM file of the CA that signed the server's certificate: connect with TLS "
                   "(default: $UAVRECON_TLS_CA)")
      ->envname("UAVRECON_TLS_CA")
      ->check(CLI::ExistingFile);
  command->add_flag("--tls", options->tls, "Connect with TLS, trusting the system's CAs");
}

namespace {

// The subcommand that runs: the deepest one parsed below `app` (`sweep submit` -> submit).
CLI::App* ChosenSubcommand(CLI::App& app) {
  CLI::App* chosen = &app;
  for (std::vector<CLI::App*> parsed = app.get_subcommands(); !parsed.empty(); parsed = chosen->get_subcommands()) {
    chosen = parsed.front();
  }
  return chosen;
}

std::string CommandPath(const CLI::App& command) {
  std::string path = command.get_name();
  for (const CLI::App* parent = command.get_parent(); parent != nullptr; parent = parent->get_parent()) {
    path = parent->get_parent() == nullptr ? absl::StrCat("uavrecon ", path) : absl::StrCat(parent->get_name(), " ", path);
  }
  return path;
}

// Runs when a global option was given (CLI11 runs the top-level command's option callbacks
// before its subcommands' ones): hands `value` to the chosen subcommand's option of that name.
void ForwardToSubcommand(CLI::App& app, const std::string& name, const std::string& value) {
  CLI::App* command = ChosenSubcommand(app);
  if (command == &app) return;  // no subcommand: CLI11 reports that one
  CLI::Option* option = command->get_option_no_throw(name);
  if (option == nullptr) throw CLI::ValidationError(name, absl::StrCat("is not an option of `", CommandPath(*command), "`"));
  if (option->count() == 0) option->add_result(value);
}

}  // namespace

void AddGlobalRemoteOptions(CLI::App& app) {
  const std::string note = " (also after the subcommand; there it wins)";
  app.add_option_function<std::string>(
      "--server", [&app](const std::string& value) { ForwardToSubcommand(app, "--server", value); },
      "Server address host:port for the remote commands (default: $UAVRECON_SERVER, else 127.0.0.1:50051)" + note);
  app.add_option_function<std::string>(
         "--timeout", [&app](const std::string& value) { ForwardToSubcommand(app, "--timeout", value); },
         "Deadline of each call in seconds, for the remote commands" + note)
      ->check(CLI::PositiveNumber);
  app.add_flag_callback(
      "--json", [&app] { ForwardToSubcommand(app, "--json", "true"); },
      "Print JSON on stdout instead of a table, for the remote commands" + note);
  app.add_option_function<std::string>(
      "--token", [&app](const std::string& value) { ForwardToSubcommand(app, "--token", value); },
      "Bearer token for the remote commands (default: $UAVRECON_TOKEN)" + note);
  app.add_option_function<std::string>(
      "--tls-ca", [&app](const std::string& value) { ForwardToSubcommand(app, "--tls-ca", value); },
      "PEM file of the CA of the server's certificate: TLS, for the remote commands" + note);
  app.add_flag_callback(
      "--tls", [&app] { ForwardToSubcommand(app, "--tls", "true"); },
      "TLS with the system's CAs, for the remote commands" + note);
}

std::string ServerAddress(const RemoteOptions& options) {
  if (!options.server.empty()) return options.server;
  if (const char* env = std::getenv("UAVRECON_SERVER"); env != nullptr && *env != '\0') return env;
  return "127.0.0.1:50051";
}

namespace {

// Adds `authorization: Bearer TOKEN` to the metadata of every call of a channel.
class BearerTokenInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit BearerTokenInterceptor(std::string credential) : credential_(std::move(credential)) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->insert({"authorization", credential_});
    }
    methods->Proceed();
  }

 private:
  const std::string credential_;
};

class BearerTokenInterceptorFactory final
    : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerTokenInterceptorFactory(const std::string& token)
      : credential_(absl::StrCat("Bearer ", token)) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo*) override {
    return new BearerTokenInterceptor(credential_);
  }

 private:
  const std::string credential_;
};

std::shared_ptr<grpc::ChannelCredentials> TransportCredentials(const RemoteOptions& options) {
  if (!options.tls && options.tls_ca.empty()) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions ssl;
  if (!options.tls_ca.empty()) {
    std::ifstream in(options.tls_ca, std::ios::binary);  // checked to exist when parsed
    std::ostringstream pem;
    pem << in.rdbuf();
    ssl.pem_root_certs = pem.str();
  }
  return grpc::SslCredentials(ssl);
}

}  // namespace

std::shared_ptr<grpc::Channel> OpenChannel(const RemoteOptions& options) {
  grpc::ChannelArguments arguments;
  arguments.SetMaxReceiveMessageSize(64 << 20);
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  if (!options.token.empty())
    interceptors.push_back(std::make_unique<BearerTokenInterceptorFactory>(options.token));
  return grpc::experimental::CreateCustomChannelWithInterceptors(
      ServerAddress(options), TransportCredentials(options), arguments, std::move(interceptors));
}

std::unique_ptr<uavrecon::v1::ReconService::Stub> Connect(const RemoteOptions& options) {
  return uavrecon::v1::ReconService::NewStub(OpenChannel(options));
}

std::unique_ptr<grpc::ClientContext> UnaryContext(const RemoteOptions& options) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(options.timeout_s * 1000)));
  return context;
}

std::string MissionName(const std::string& id_or_name) {
  return absl::StartsWith(id_or_name, "missions/") ? id_or_name : absl::StrCat("missions/", id_or_name);
}

grpc::Status DownloadArtifactBytes(uavrecon::v1::ReconService::Stub& stub, const std::string& name,
                                   uavrecon::v1::ArtifactKind kind, std::string* bytes, std::string* sha256) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::minutes(10));
  uavrecon::v1::DownloadArtifactRequest request;
  request.set_name(name);
  request.set_kind(kind);
  auto reader = stub.DownloadArtifact(&context, request);
  bytes->clear();
  int64_t total = -1;
  std::string announced_sha256;
  uavrecon::v1::FileChunk chunk;
  while (reader->Read(&chunk)) {
    if (total < 0) {
      total = chunk.total_size_bytes();
      announced_sha256 = chunk.sha256();
      bytes->reserve(static_cast<size_t>(std::max<int64_t>(total, 0)));
    }
    *bytes += chunk.data();
  }
  grpc::Status status = reader->Finish();
  if (!status.ok()) return status;
  if (static_cast<int64_t>(bytes->size()) != total) {
    return grpc::Status(grpc::StatusCode::DATA_LOSS, absl::StrCat("received ", bytes->size(), " of ", total, " bytes"));
  }
  // The server sends the digest it stored with the file: bytes that changed on its disk or
  // on the way do not match it.
  if (const std::string received = proto::Sha256Hex(*bytes); received != announced_sha256) {
    return grpc::Status(grpc::StatusCode::DATA_LOSS,
                        absl::StrCat("the received bytes have SHA-256 ", received, ", the server stored ",
                                     announced_sha256.empty() ? "none" : announced_sha256));
  }
  if (sha256 != nullptr) *sha256 = announced_sha256;
  return status;
}

int ReportRpcError(const RemoteOptions& options, const std::string& what, const grpc::Status& status) {
  std::cerr << "uavrecon: " << what << ": " << status.error_message();
  switch (status.error_code()) {
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      std::cerr << " (is uavrecon-server running at " << ServerAddress(options)
                << "? set --server or UAVRECON_SERVER)\n";
      return kExitServerUnreachable;
    case grpc::StatusCode::NOT_FOUND:
      std::cerr << "\n";
      return kExitNotFound;
    case grpc::StatusCode::UNAUTHENTICATED:
      std::cerr
          << " (give a token of the server's --auth-tokens file with --token or UAVRECON_TOKEN)\n";
      return kExitNotAuthorized;
    case grpc::StatusCode::PERMISSION_DENIED:
      std::cerr << "\n";
      return kExitNotAuthorized;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::ALREADY_EXISTS:
    case grpc::StatusCode::FAILED_PRECONDITION:
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
    case grpc::StatusCode::OUT_OF_RANGE:
      std::cerr << "\n";
      return kExitBadInput;
    default:
      std::cerr << " (" << static_cast<int>(status.error_code()) << ")\n";
      return kExitError;
  }
}

}  // namespace uavrecon::client
