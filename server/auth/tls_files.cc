#include "server/auth/tls_files.h"

#include <openssl/err.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

#include <fstream>
#include <memory>
#include <sstream>

#include "absl/strings/str_cat.h"

namespace uavrecon::server::auth {
namespace {

std::string OpenSslReason() {
  const unsigned long error = ERR_get_error();
  ERR_clear_error();
  if (error == 0) return "unknown reason";
  char text[256] = {};
  ERR_error_string_n(error, text, sizeof(text));
  return text;
}

absl::StatusOr<std::string> ReadFile(const std::filesystem::path& path, const char* flag) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return absl::InvalidArgumentError(absl::StrCat(flag, " '", path.string(), "' cannot be read"));
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace

absl::Status ValidateTlsFiles(const TlsFiles& files) {
  if (!files.enabled()) return absl::OkStatus();
  return MakeServerSslContext(files).status();
}

absl::StatusOr<std::shared_ptr<SSL_CTX>> MakeServerSslContext(const TlsFiles& files) {
  if (files.certificate_chain.empty() || files.private_key.empty()) {
    return absl::InvalidArgumentError("TLS needs both --tls-cert and --tls-key");
  }
  for (const auto& [path, flag] :
       {std::pair{files.certificate_chain, "--tls-cert"}, {files.private_key, "--tls-key"}}) {
    if (absl::StatusOr<std::string> bytes = ReadFile(path, flag); !bytes.ok())
      return bytes.status();
  }
  std::shared_ptr<SSL_CTX> context(SSL_CTX_new(TLS_server_method()), SSL_CTX_free);
  if (context == nullptr) return absl::InternalError(absl::StrCat("OpenSSL: ", OpenSslReason()));
  SSL_CTX_set_min_proto_version(context.get(), TLS1_2_VERSION);
  SSL_CTX_set_mode(context.get(),
                   SSL_MODE_ENABLE_PARTIAL_WRITE | SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER);
  if (SSL_CTX_use_certificate_chain_file(context.get(), files.certificate_chain.c_str()) != 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-cert '", files.certificate_chain.string(),
                     "' is not a PEM certificate: ", OpenSslReason()));
  }
  if (SSL_CTX_use_PrivateKey_file(context.get(), files.private_key.c_str(), SSL_FILETYPE_PEM) !=
      1) {
    // OpenSSL checks the key against the certificate as it loads it.
    const bool mismatch = ERR_GET_REASON(ERR_peek_last_error()) == X509_R_KEY_VALUES_MISMATCH;
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-key '", files.private_key.string(),
                     mismatch ? "' does not match the certificate of --tls-cert: "
                              : "' is not a PEM private key: ",
                     OpenSslReason()));
  }
  if (SSL_CTX_check_private_key(context.get()) != 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-key '", files.private_key.string(),
                     "' does not match the certificate of --tls-cert: ", OpenSslReason()));
  }
  return context;
}

absl::StatusOr<TlsPem> ReadTlsPem(const TlsFiles& files) {
  absl::StatusOr<std::string> chain = ReadFile(files.certificate_chain, "--tls-cert");
  if (!chain.ok()) return chain.status();
  absl::StatusOr<std::string> key = ReadFile(files.private_key, "--tls-key");
  if (!key.ok()) return key.status();
  return TlsPem{*std::move(chain), *std::move(key)};
}

}  // namespace uavrecon::server::auth
