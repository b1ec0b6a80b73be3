#include "server/http/http_gateway.h"

#include <httplib.h>

#include <fstream>
#include <sstream>

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "proto/artifact_kinds.h"
#include "proto/json.h"
#include "server/host_port.h"
#include "server/http/guarded_server.h"
#include "server/http/json.h"
#include "server/http/request_guard.h"
#include "server/http/sse_stream.h"
#include "server/http/viewer_files.h"
#include "server/host_port.h"
#include "server/server_log.h"
#include "sim/spec/json.h"

namespace uavrecon::server::http {
namespace v1 = ::uavrecon::v1;
namespace {

void Reply(httplib::Response& res, const absl::Status& status) {
  res.status = HttpStatusFor(status.code());
  res.set_content(ErrorJson(status), "application/json");
}

void ReplyJson(httplib::Response& res, const google::protobuf::Message& message) {
  absl::StatusOr<std::string> json = proto::MessageToJson(message);
  if (!json.ok()) return Reply(res, json.status());
  res.status = 200;
  res.set_content(*json, "application/json");
}

template <typename T>
void ReplyResult(httplib::Response& res, const absl::StatusOr<T>& result) {
  if (!result.ok()) return Reply(res, result.status());
  ReplyJson(res, *result);
}

void MethodNotAllowed(httplib::Response& res, const char* allowed) {
  res.set_header("Allow", allowed);
  Reply(res, absl::Status(absl::StatusCode::kUnimplemented, absl::StrCat("method not allowed here; use ", allowed)));
  res.status = 405;
}

std::string MissionNameOf(const httplib::Request& req) { return absl::StrCat("missions/", req.matches[1].str()); }

absl::StatusOr<v1::ArtifactKind> ArtifactKindOfFile(const std::string& file_name) {
  if (std::optional<v1::ArtifactKind> kind = proto::ArtifactKindOfFileName(file_name)) return *kind;
  return absl::NotFoundError(
      absl::StrCat("no artifact named '", file_name.substr(0, 80), "' (", proto::ArtifactFileNameList(), ")"));
}

const char* ContentTypeOf(v1::ArtifactKind kind) {
  switch (kind) {
    case v1::CLOUD_PLY: return "application/octet-stream";
    case v1::SUMMARY_JSON: return "application/json";
    case v1::METRICS_CSV:
    case v1::NBVS_CSV: return "text/csv";
    default: return "text/plain";
  }
}

void ReplyFile(httplib::Response& res, const absl::StatusOr<storage::ArtifactRecord>& artifact) {
  if (!artifact.ok()) return Reply(res, artifact.status());
  std::ifstream file(artifact->path, std::ios::binary);
  if (!file) return Reply(res, absl::DataLossError("the stored file is missing"));
  std::ostringstream bytes;
  bytes << file.rdbuf();
  res.set_header("X-Content-SHA256", artifact->sha256);
  res.set_content(bytes.str(), ContentTypeOf(artifact->kind));
}

}  // namespace

absl::Status ValidateHttpOptions(const HttpOptions& options) {
  std::vector<std::string> problems;
  if (absl::StatusOr<HostPort> address = ParseHostPort("http address", options.address); !address.ok()) {
    problems.push_back(std::string(address.status().message()));
  } else if (std::string exposed = ExposureProblem("http address", *address,
                                                   options.tokens != nullptr, options.insecure);
             !exposed.empty()) {
    problems.push_back(exposed);
  }
  if (absl::Status tls = auth::ValidateTlsFiles(options.tls); !tls.ok())
    problems.push_back(std::string(tls.message()));
  const ConnectionLimits& connections = options.connections;
  if (connections.max_connections_per_client < 1 ||
      connections.max_connections_per_client >= options.threads) {
    problems.push_back(absl::StrCat(
        "http max_connections_per_client must be in [1, threads = ", options.threads,
        ") so one client cannot hold every thread, got ", connections.max_connections_per_client));
  }
  const std::pair<const char*, std::chrono::milliseconds> timeouts[] = {
      {"request_read_deadline", connections.request_read_deadline},
      {"idle_timeout", connections.idle_timeout},
      {"write_timeout", connections.write_timeout}};
  for (const auto& [name, timeout] : timeouts) {
    if (timeout < std::chrono::milliseconds(100)) {
      problems.push_back(
          absl::StrCat("http ", name, " must be >= 100 ms, got ", timeout.count(), " ms"));
    }
  }
  if (connections.max_requests_per_connection < 1) {
    problems.push_back(absl::StrCat("http max_requests_per_connection must be >= 1, got ",
                                    connections.max_requests_per_connection));
  }
  if (options.threads < 2) problems.push_back(absl::StrCat("http threads must be >= 2, got ", options.threads));
  if (options.max_event_streams < 1 || options.max_event_streams >= options.threads) {
    problems.push_back(absl::StrCat("http max_event_streams must be in [1, threads = ", options.threads,
                                    ") so the API keeps threads, got ", options.max_event_streams));
  }
  if (options.max_body_bytes < 1024) {
    problems.push_back(absl::StrCat("http max_body_bytes must be >= 1024, got ", options.max_body_bytes));
  }
  if (!options.web_dir.empty() && !std::filesystem::is_directory(options.web_dir)) {
    problems.push_back(absl::StrCat("web_dir '", options.web_dir.string(), "' is not a folder"));
  }
  if (problems.empty()) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrJoin(problems, "\n"));
}

absl::StatusOr<std::unique_ptr<HttpGateway>> HttpGateway::Start(MissionService* service, const HttpOptions& options) {
  if (absl::Status valid = ValidateHttpOptions(options); !valid.ok()) return valid;
  const HostPort address = *ParseHostPort("http address", options.address);
  const int port = address.port;
  std::unique_ptr<HttpGateway> gateway(new HttpGateway());
  gateway->service_ = service;
  gateway->options_ = options;
  std::shared_ptr<SSL_CTX> tls;
  if (options.tls.enabled()) {
    absl::StatusOr<std::shared_ptr<SSL_CTX>> context = auth::MakeServerSslContext(options.tls);
    if (!context.ok()) return context.status();
    tls = *std::move(context);
  }
  gateway->server_ = std::make_unique<GuardedServer>(options.connections, std::move(tls));
  const int threads = options.threads;
  gateway->server_->new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  gateway->server_->set_payload_max_length(static_cast<size_t>(options.max_body_bytes));
  gateway->Routes();
  const std::string& host = address.host;
  if (port == 0) {
    gateway->port_ = gateway->server_->bind_to_any_port(host);
  } else {
    gateway->port_ = gateway->server_->bind_to_port(host, port) ? port : -1;
  }
  if (gateway->port_ <= 0) return absl::UnavailableError(absl::StrCat("cannot listen on http ", options.address));
  httplib::Server* server = gateway->server_.get();
  gateway->thread_ = std::thread([server] { server->listen_after_bind(); });
  while (!server->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ServerLog(absl::StrCat(
      options.tls.enabled() ? "https" : "http", " listening on ", host, ":", gateway->port_,
      options.web_dir.empty() ? "" : absl::StrCat(", viewer from ", options.web_dir.string())));
  return gateway;
}

HttpGateway::~HttpGateway() { Stop(); }

void HttpGateway::Stop() {
  if (stopping_.exchange(true)) return;
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

void HttpGateway::Routes() {
  Guards();
  MissionRoutes();
  ArtifactRoutes();
  EventRoutes();
  CompareRoutes();
  ViewerRoutes();  // last: it answers every GET no other route took
}

void HttpGateway::Guards() {
  httplib::Server& svr = *server_;
  svr.set_logger([](const httplib::Request& req, const httplib::Response& res) {
    // The path is the client's: escaped, so a %0a in a URL cannot forge a log line.
    ServerLog(absl::StrCat("HTTP ", absl::CHexEscape(req.method), " ", absl::CHexEscape(req.path), " -> ", res.status));
  });
  RequestGuardOptions guard;
  guard.bound_host = ParseHostPort("http address", options_.address)->host;
  guard.allowed_hosts = options_.allowed_hosts;
  svr.set_pre_routing_handler([guard, tokens = options_.tokens](const httplib::Request& req,
                                                                httplib::Response& res) {
    std::optional<Refusal> refusal =
        CheckRequest(req.method, req.get_header_value("Host"), req.get_header_value("Origin"),
                     req.get_header_value("Content-Type"), guard);
    if (refusal.has_value()) {
      Reply(res, absl::PermissionDeniedError(refusal->message));
      res.status = refusal->http_status;
      return httplib::Server::HandlerResponse::Handled;
    }
    const std::optional<auth::Access> needed = AccessNeeded(req.method, req.path);
    if (tokens == nullptr || !needed.has_value())
      return httplib::Server::HandlerResponse::Unhandled;
    const absl::Status allowed =
        tokens->Authorize(CredentialOf(req.method, req.path, req.get_header_value("Authorization"),
                                       req.get_param_value("access_token")),
                          *needed);
    if (allowed.ok()) return httplib::Server::HandlerResponse::Unhandled;
    if (allowed.code() == absl::StatusCode::kUnauthenticated) {
      res.set_header("WWW-Authenticate", R"(Bearer realm="uavrecon")");
    }
    Reply(res, allowed);
    return httplib::Server::HandlerResponse::Handled;
  });
  svr.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.status == 404 && absl::StartsWith(req.path, "/api/") && res.body.empty()) {
      Reply(res, absl::NotFoundError(absl::StrCat("no API resource at ", req.path)));
    }
  });
  svr.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    Reply(res, absl::InternalError("internal error"));
  });
}

void HttpGateway::MissionRoutes() {
  httplib::Server& svr = *server_;
  MissionService* service = service_;
  svr.Get("/healthz", [](const httplib::Request&, httplib::Response& res) { res.set_content("ok", "text/plain"); });

  svr.Get("/api/v1/missions", [service](const httplib::Request& req, httplib::Response& res) {
    v1::ListMissionsRequest request;
    if (req.has_param("page_size")) {
      int page_size = 0;
      if (!absl::SimpleAtoi(req.get_param_value("page_size"), &page_size)) {
        return Reply(res, absl::InvalidArgumentError(
                              absl::StrCat("page_size '", req.get_param_value("page_size"), "' is not an integer")));
      }
      request.set_page_size(page_size);
    }
    request.set_page_token(req.get_param_value("page_token"));
    request.set_filter(req.get_param_value("filter"));
    ReplyResult(res, service->List(request));
  });

  svr.Post("/api/v1/missions", [service](const httplib::Request& req, httplib::Response& res) {
    absl::StatusOr<v1::MissionSpec> spec = spec::MissionSpecFromJson(req.body.empty() ? "{}" : req.body);
    if (!spec.ok()) return Reply(res, absl::InvalidArgumentError(absl::StrCat("body: ", spec.status().message())));
    v1::CreateMissionRequest request;
    *request.mutable_mission()->mutable_spec() = *spec;
    request.set_mission_id(req.get_param_value("mission_id"));
    request.set_request_id(req.get_param_value("request_id"));
    for (size_t i = 0; i < req.get_param_value_count("label"); ++i) {
      const std::string label = req.get_param_value("label", i);
      const size_t equals = label.find('=');
      if (equals == std::string::npos || equals == 0) {
        return Reply(res, absl::InvalidArgumentError(absl::StrCat("label '", label, "' must be KEY=VALUE")));
      }
      (*request.mutable_mission()->mutable_labels())[label.substr(0, equals)] = label.substr(equals + 1);
    }
    ReplyResult(res, service->Create(request));
  });
  svr.Delete("/api/v1/missions", [](const httplib::Request&, httplib::Response& res) { MethodNotAllowed(res, "GET, POST"); });

  svr.Get(R"(/api/v1/missions/([^/:]+))", [service](const httplib::Request& req, httplib::Response& res) {
    ReplyResult(res, service->Get(MissionNameOf(req)));
  });
  svr.Delete(R"(/api/v1/missions/([^/:]+))", [service](const httplib::Request& req, httplib::Response& res) {
    const absl::Status status = service->Delete(MissionNameOf(req));
    if (!status.ok()) return Reply(res, status);
    res.set_content("{}", "application/json");
  });
  svr.Post(R"(/api/v1/missions/([^/:]+))", [](const httplib::Request&, httplib::Response& res) {
    MethodNotAllowed(res, "GET, DELETE (cancel with POST .../{id}:cancel)");
  });
  svr.Post(R"(/api/v1/missions/([^/:]+):cancel)", [service](const httplib::Request& req, httplib::Response& res) {
    ReplyResult(res, service->Cancel(MissionNameOf(req)));
  });
  svr.Get(R"(/api/v1/missions/([^/:]+):cancel)", [](const httplib::Request&, httplib::Response& res) {
    MethodNotAllowed(res, "POST");
  });
}

void HttpGateway::ArtifactRoutes() {
  httplib::Server& svr = *server_;
  MissionService* service = service_;
  svr.Get(R"(/api/v1/missions/([^/:]+)/cloud\.ply)", [service](const httplib::Request& req, httplib::Response& res) {
    ReplyFile(res, service->Artifact(MissionNameOf(req), v1::CLOUD_PLY));
  });
  svr.Get(R"(/api/v1/missions/([^/:]+)/live_cloud\.ply)", [service](const httplib::Request& req, httplib::Response& res) {
    absl::StatusOr<std::string> cloud = service->LiveCloud(MissionNameOf(req));
    if (!cloud.ok()) return Reply(res, cloud.status());
    res.set_header("Cache-Control", "no-store");
    res.set_content(*cloud, "application/octet-stream");
  });
  svr.Get(R"(/api/v1/missions/([^/:]+)/artifacts/([^/]+))", [service](const httplib::Request& req, httplib::Response& res) {
    absl::StatusOr<v1::ArtifactKind> kind = ArtifactKindOfFile(req.matches[2].str());
    if (!kind.ok()) return Reply(res, kind.status());
    ReplyFile(res, service->Artifact(MissionNameOf(req), *kind));
  });
}

void HttpGateway::EventRoutes() {
  httplib::Server& svr = *server_;
  MissionService* service = service_;
  svr.Get(R"(/api/v1/missions/([^/:]+)/events)", [this, service](const httplib::Request& req, httplib::Response& res) {
    int64_t after = 0;
    const std::string resume = req.has_header("Last-Event-ID") ? req.get_header_value("Last-Event-ID")
                                                                : req.get_param_value("after");
    if (!resume.empty() && !absl::SimpleAtoi(resume, &after)) {
      return Reply(res, absl::InvalidArgumentError(absl::StrCat("Last-Event-ID / after '", resume, "' is not a sequence number")));
    }
    absl::StatusOr<std::string> id = service->CheckWatch(MissionNameOf(req), after);
    if (!id.ok()) return Reply(res, id.status());
    if (event_streams_.fetch_add(1) >= options_.max_event_streams) {
      event_streams_.fetch_sub(1);
      return Reply(res, absl::UnavailableError(absl::StrCat("too many open event streams (", options_.max_event_streams,
                                                            "); try again later")));
    }
    auto stream = std::make_shared<SseStream>(service->repository(), service->hub(), *id, after,
                                              service->limits().watch_queue_capacity);
    if (!stream->error().ok()) {  // an error status, not an empty 200 stream
      stream->Close();
      event_streams_.fetch_sub(1);
      return Reply(res, stream->error());
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, stream](size_t, httplib::DataSink& sink) {
          if (stopping_.load()) return false;
          std::optional<std::string> chunk = stream->NextChunk(std::chrono::milliseconds(1000));
          if (!chunk.has_value()) {
            sink.done();
            return true;
          }
          return sink.write(chunk->data(), chunk->size());
        },
        [this, stream](bool) {
          stream->Close();
          event_streams_.fetch_sub(1);
        });
  });
}

void HttpGateway::CompareRoutes() {
  httplib::Server& svr = *server_;
  MissionService* service = service_;
  svr.Post("/api/v1/compare", [service](const httplib::Request& req, httplib::Response& res) {
    v1::CompareMissionsRequest request;
    request.set_name(req.get_param_value("name"));
    request.set_reference_name(req.get_param_value("reference_name"));
    if (req.has_param("max_correspondence_m")) {
      double d_max = 0;
      if (!absl::SimpleAtod(req.get_param_value("max_correspondence_m"), &d_max)) {
        return Reply(res, absl::InvalidArgumentError("max_correspondence_m is not a number"));
      }
      request.set_max_correspondence_m(d_max);
    }
    ReplyResult(res, service->Compare(request));
  });
  svr.Get("/api/v1/compare", [](const httplib::Request&, httplib::Response& res) { MethodNotAllowed(res, "POST"); });
}

void HttpGateway::ViewerRoutes() {
  httplib::Server& svr = *server_;
  // The viewer's files only (viewer_files.h), not whatever else the folder holds. Registered
  // last: a path no route above took, or a GET of a file outside the allowlist, is a 404.
  svr.Get(R"(/.*)", [web_dir = options_.web_dir](const httplib::Request& req, httplib::Response& res) {
    if (absl::StartsWith(req.path, "/api/")) return Reply(res, absl::NotFoundError(absl::StrCat("no API resource at ", req.path)));
    std::optional<ViewerFile> file = ResolveViewerFile(web_dir, req.path);
    std::ifstream in;
    if (file.has_value()) in.open(file->path, std::ios::binary);
    if (!file.has_value() || !in) {
      res.status = 404;
      res.set_content("not found", "text/plain");
      return;
    }
    std::ostringstream bytes;
    bytes << in.rdbuf();
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_content(bytes.str(), file->content_type);
  });
}

}  // namespace uavrecon::server::http
