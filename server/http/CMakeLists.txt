# cpp-httplib from Debian (libcpp-httplib-dev) is built as a shared library in "split" mode:
# the header declares, libcpp-httplib.so defines. Found through its pkg-config file.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
uavrecon_library(uavrecon_server_http
  SOURCES json.cc sse_stream.cc request_guard.cc viewer_files.cc connection_table.cc connection_stream.cc
          guarded_server.cc http_gateway.cc
  DEPS uavrecon_server uavrecon_server_auth absl::statusor PkgConfig::CPP_HTTPLIB
  PRIVATE_DEPS uavrecon_sim_spec nlohmann_json::nlohmann_json absl::strings Threads::Threads)
