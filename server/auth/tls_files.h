// The server's TLS certificate chain and private key (PEM files), shared by gRPC and HTTPS.
#ifndef UAVRECON_SERVER_AUTH_TLS_FILES_H_
#define UAVRECON_SERVER_AUTH_TLS_FILES_H_

#include <openssl/ssl.h>

#include <filesystem>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace uavrecon::server::auth {

struct TlsFiles {
  std::filesystem::path certificate_chain;  // PEM: the server certificate, then intermediates
  std::filesystem::path private_key;        // PEM, unencrypted
  bool enabled() const { return !certificate_chain.empty() || !private_key.empty(); }
};

struct TlsPem {
  std::string certificate_chain;
  std::string private_key;
};

// Both files or neither; when both, they parse as PEM and the key matches the certificate.
// INVALID_ARGUMENT naming the file (--tls-cert / --tls-key) and OpenSSL's reason.
absl::Status ValidateTlsFiles(const TlsFiles& files);
// An OpenSSL server context with the chain and key loaded, TLS 1.2 at least (HTTPS).
// Errors as ValidateTlsFiles. Precondition: files.enabled().
absl::StatusOr<std::shared_ptr<SSL_CTX>> MakeServerSslContext(const TlsFiles& files);
// The two files' contents (gRPC's SslServerCredentials take PEM text). Precondition:
// ValidateTlsFiles(files) is OK and files.enabled().
absl::StatusOr<TlsPem> ReadTlsPem(const TlsFiles& files);

}  // namespace uavrecon::server::auth

#endif  // UAVRECON_SERVER_AUTH_TLS_FILES_H_
