find_package(OpenSSL REQUIRED)
uavrecon_library(uavrecon_server_auth
  SOURCES token_table.cc tls_files.cc
  DEPS absl::status absl::statusor absl::strings OpenSSL::SSL
  PRIVATE_DEPS OpenSSL::Crypto)
