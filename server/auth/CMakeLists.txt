find_package(OpenSSL REQUIRED)
uavrecon_library(uavrecon_server_auth
  SOURCES token_table.cc tls_files.cc call_authorization.cc
  DEPS absl::status absl::statusor absl::strings OpenSSL::SSL gRPC::grpc++
  PRIVATE_DEPS OpenSSL::Crypto)
