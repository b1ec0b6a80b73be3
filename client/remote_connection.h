// What every remote command shares: the server address (--server, else $UAVRECON_SERVER,
// else 127.0.0.1:50051), the bearer token (--token, else $UAVRECON_TOKEN), TLS (--tls-ca
// FILE, else $UAVRECON_TLS_CA, or --tls for the system's CAs), a channel, deadlines on unary
// calls, and one mapping from gRPC status to message and exit code (exit_codes.h:
// 4 unreachable, 5 not found, 2 bad input, 6 not authorized). --server, --token, --tls-ca,
// --tls, --timeout and --json may come before or after the subcommand.
#ifndef UAVRECON_CLIENT_REMOTE_CONNECTION_H_
#define UAVRECON_CLIENT_REMOTE_CONNECTION_H_

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "CLI/CLI.hpp"
#include "uavrecon/v1/service.grpc.pb.h"

namespace uavrecon::client {

struct RemoteOptions {
  std::string server;       // empty: $UAVRECON_SERVER or the default
  std::string token;        // sent as `authorization: Bearer TOKEN`; empty: none
  std::string tls_ca;       // PEM file of the CAs to trust; set: TLS
  bool tls = false;         // TLS with the system's CAs (implied by tls_ca)
  double timeout_s = 30.0;  // deadline of each unary call
  bool json = false;        // machine output on stdout
};

// Adds --server, --token ($UAVRECON_TOKEN), --tls-ca ($UAVRECON_TLS_CA), --tls, --timeout and
// --json to a remote subcommand.
void AddRemoteOptions(CLI::App* command, RemoteOptions* options);

// Lets --server, --timeout and --json also come before the subcommand, as kubectl, docker
// and gh take their global flags: `uavrecon --server HOST:PORT submit spec.json`. Adds them to
// `app` (the top-level command); given there, each goes to the subcommand that runs as if given
// after it, and given on both sides, the one after the subcommand wins. A subcommand that does
// not take it (`uavrecon --server X run spec.json`) is a parse error naming both (exit 2).
// Call once, after every subcommand has been added.
void AddGlobalRemoteOptions(CLI::App& app);

std::string ServerAddress(const RemoteOptions& options);
// A channel to ServerAddress(options): TLS when options.tls or tls_ca, with the token (if any)
// on every call.
std::shared_ptr<grpc::Channel> OpenChannel(const RemoteOptions& options);
std::unique_ptr<uavrecon::v1::ReconService::Stub> Connect(const RemoteOptions& options);
// A context with the unary deadline.
std::unique_ptr<grpc::ClientContext> UnaryContext(const RemoteOptions& options);

// "abc" -> "missions/abc"; names already in that form are kept.
std::string MissionName(const std::string& id_or_name);

// Downloads a stored artifact of mission `name` whole into `bytes` (and its SHA-256 into
// `sha256` when not null), with a 10-minute deadline. DATA_LOSS for a short transfer or for
// bytes whose SHA-256 is not the one the server stored with the file.
grpc::Status DownloadArtifactBytes(uavrecon::v1::ReconService::Stub& stub, const std::string& name,
                                   uavrecon::v1::ArtifactKind kind, std::string* bytes, std::string* sha256 = nullptr);

// Prints "uavrecon: <what>: <message>" on stderr (with a hint for an unreachable server) and
// returns the exit code for the status.
int ReportRpcError(const RemoteOptions& options, const std::string& what, const grpc::Status& status);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_REMOTE_CONNECTION_H_
