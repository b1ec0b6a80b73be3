#include "server/mission_service.h"

#include <random>
#include <system_error>
#include <fstream>
#include <sstream>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "proto/artifact_kinds.h"
#include "server/result_import.h"
#include "server/server_log.h"
#include "sim/eval/icp_fitness.h"
#include "sim/mission/result_files.h"
#include "sim/spec/validate.h"
#include "sim/world/mesh_loader.h"
#include "storage/artifact_files.h"

namespace uavrecon::server {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
namespace {

// As Kubernetes bounds labels per object: enough for sweeps (a handful each), small enough
// that a request cannot make every List answer heavy.
constexpr int kMaxLabelsPerMission = 64;

absl::Status ValidateLabels(const google::protobuf::Map<std::string, std::string>& labels) {
  if (labels.size() > static_cast<size_t>(kMaxLabelsPerMission)) {
    return absl::InvalidArgumentError(
        absl::StrCat("mission.labels: at most ", kMaxLabelsPerMission, " labels, got ", labels.size()));
  }
  for (const auto& [key, value] : labels) {
    bool key_ok = !key.empty() && key.size() <= 63 && absl::ascii_islower(key.front());
    for (char c : key) key_ok = key_ok && (absl::ascii_islower(c) || absl::ascii_isdigit(c) || c == '_' || c == '-');
    if (!key_ok) {
      return absl::InvalidArgumentError(absl::StrCat("mission.labels: key '", key.substr(0, 80),
                                                     "' must be 1-63 characters of a-z, 0-9, '_', '-', starting with a letter"));
    }
    bool value_ok = value.size() <= 256;
    for (char c : value) value_ok = value_ok && absl::ascii_isprint(c);
    if (!value_ok) {
      return absl::InvalidArgumentError(absl::StrCat("mission.labels[", key, "]: value must be at most 256 printable characters"));
    }
  }
  return absl::OkStatus();
}

// `status` with the server's own folders taken out of its message: a client named its file
// "part.obj" (an upload) or "meshes/part.obj" (an asset), and learns nothing of where the
// server keeps them.
absl::Status WithoutServerPaths(const absl::Status& status, const fs::path& staging_dir, const fs::path& assets_dir) {
  std::vector<std::pair<std::string, std::string>> replacements = {{staging_dir.string() + "/", ""}};
  if (!assets_dir.empty()) replacements.push_back({assets_dir.string() + "/", ""});
  return absl::Status(status.code(), absl::StrReplaceAll(status.message(), replacements));
}

absl::StatusOr<spec::MeshFacts> InspectMesh(const fs::path& path, const v1::MeshSpec& mesh) {
  return world::InspectMeshFile(path, mesh);
}

// A folder for checking a spec with its uploads before the mission exists; removed on scope
// exit (and by the repository's Open after a crash, as it is no mission's folder).
class StagingFolder {
 public:
  explicit StagingFolder(const fs::path& uploads_root) {
    std::random_device random;
    path_ = uploads_root / absl::StrFormat(".staging-%08x%08x", random(), random());
  }
  ~StagingFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  absl::Status Write(const std::map<std::string, std::string>& files) {
    if (files.empty()) return absl::OkStatus();
    std::error_code error;
    fs::create_directories(path_, error);
    if (error) return absl::InternalError(absl::StrCat("cannot stage uploads: ", error.message()));
    for (const auto& [name, bytes] : files) {
      if (absl::Status s = storage::WriteFileDurably(path_ / name, bytes); !s.ok()) return s;
    }
    return absl::OkStatus();
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

absl::StatusOr<std::string> MissionIdFromName(const std::string& field, const std::string& name) {
  absl::string_view id = name;
  if (!absl::ConsumePrefix(&id, "missions/") || !storage::ValidateMissionId(id).ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, " '", name.substr(0, 100), "' must be missions/{mission_id} (a-z, 0-9, '-')"));
  }
  return std::string(id);
}

absl::StatusOr<v1::Mission> MissionService::Create(const v1::CreateMissionRequest& request) {
  if (!accepting_.load()) return absl::UnavailableError("the server is shutting down; submit again after it restarts");
  if (!request.has_mission() || !request.mission().has_spec()) {
    return absl::InvalidArgumentError("mission.spec is required (print a complete one with `uavrecon spec default`)");
  }
  if (!request.mission_id().empty()) {
    if (absl::Status s = storage::ValidateMissionId(request.mission_id()); !s.ok()) return s;
  }
  if (absl::Status s = ValidateLabels(request.mission().labels()); !s.ok()) return s;
  absl::StatusOr<std::map<std::string, std::string>> uploads = CheckUploads(request.assets(), limits_.max_upload_bytes);
  if (!uploads.ok()) return uploads.status();

  StagingFolder staging(repository_->data_dir() / "uploads");
  if (absl::Status s = staging.Write(*uploads); !s.ok()) return s;
  absl::StatusOr<v1::MissionSpec> resolved = assets_->Resolve(request.mission().spec(), staging.path());
  if (!resolved.ok()) return WithoutServerPaths(resolved.status(), staging.path(), assets_->assets_dir());
  spec::ValidationOptions options;
  options.check_files = true;
  options.inspect_mesh = InspectMesh;
  options.cost_limits = limits_.cost;
  if (absl::Status s = spec::ValidateMissionSpec(*resolved, options); !s.ok()) {
    return WithoutServerPaths(absl::InvalidArgumentError(absl::StrCat("mission.spec is not valid:\n", s.message())),
                              staging.path(), assets_->assets_dir());
  }
  if (pool_->QueueFull()) {
    return absl::ResourceExhaustedError("the run queue is full; try again when missions have finished");
  }
  v1::Mission stored;
  *stored.mutable_spec() = request.mission().spec();
  *stored.mutable_labels() = request.mission().labels();
  absl::StatusOr<storage::CreateOutcome> outcome =
      repository_->CreateMission(stored, request.mission_id(), request.request_id(), *uploads);
  if (!outcome.ok()) return outcome.status();
  if (outcome->created) {
    const std::string id = outcome->mission.name().substr(std::string_view("missions/").size());
    if (absl::Status s = pool_->Enqueue(id, /*ignore_capacity=*/true); !s.ok()) {
      // Shutting down: the mission stays PENDING and runs after the next start.
      ServerLog(absl::StrCat("mission ", id, " stays PENDING: ", s.message()));
    }
  }
  return outcome->mission;
}

absl::StatusOr<v1::Mission> MissionService::Import(const v1::ImportMissionRequest& request) {
  if (!accepting_.load()) return absl::UnavailableError("the server is shutting down; import again after it restarts");
  if (request.mission_id().empty()) return absl::InvalidArgumentError("mission_id is required for an import");
  if (absl::Status s = storage::ValidateMissionId(request.mission_id()); !s.ok()) return s;
  if (absl::Status s = ValidateLabels(request.labels()); !s.ok()) return s;
  ImportedResults results;
  results.mission_id = request.mission_id();
  if (request.has_spec()) {
    spec::ValidationOptions options;
    options.check_files = false;  // it ran elsewhere; its meshes and textures stay there
    if (absl::Status s = spec::ValidateMissionSpec(request.spec(), options); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("spec is not valid:\n", s.message()));
    }
    results.spec = request.spec();
  }
  results.labels.insert(request.labels().begin(), request.labels().end());
  int64_t total_bytes = 0;
  for (const v1::ImportedArtifact& artifact : request.artifacts()) {
    if (artifact.kind() == v1::ARTIFACT_KIND_UNSPECIFIED || !v1::ArtifactKind_IsValid(artifact.kind())) {
      return absl::InvalidArgumentError(absl::StrCat("artifacts: kind ", artifact.kind(), " is not an artifact kind"));
    }
    for (const storage::ArtifactContent& earlier : results.artifacts) {
      if (earlier.kind == artifact.kind()) {
        return absl::InvalidArgumentError(
            absl::StrCat("artifacts: ", v1::ArtifactKind_Name(artifact.kind()), " is given more than once"));
      }
    }
    total_bytes += static_cast<int64_t>(artifact.content().size());
    results.artifacts.push_back({artifact.kind(), artifact.content()});
  }
  if (total_bytes > limits_.max_upload_bytes) {
    return absl::InvalidArgumentError(absl::StrCat("artifacts: ", total_bytes, " bytes in all, more than the limit of ",
                                                   limits_.max_upload_bytes));
  }
  absl::StatusOr<v1::Mission> stored = StoreImportedResults(*repository_, results);
  if (stored.ok()) ServerLog(absl::StrCat("imported mission ", request.mission_id()));
  return stored;
}

absl::StatusOr<v1::Mission> MissionService::Cancel(const std::string& name) {
  absl::StatusOr<std::string> id = MissionIdFromName("name", name);
  if (!id.ok()) return id.status();
  absl::StatusOr<v1::Mission> mission = repository_->GetMission(*id);
  if (!mission.ok()) return mission.status();
  if (mission->state() != v1::Mission::PENDING && mission->state() != v1::Mission::RUNNING) {
    return absl::FailedPreconditionError(absl::StrCat("mission '", *id, "' has already ended (",
                                                      v1::Mission::State_Name(mission->state()), ")"));
  }
  switch (pool_->Cancel(*id)) {
    case MissionWorkerPool::CancelOutcome::kSignalledRunning:
      break;  // it ends CANCELLED within one camera period, with what it built stored
    case MissionWorkerPool::CancelOutcome::kRemovedFromQueue:
    case MissionWorkerPool::CancelOutcome::kNotHere:
      if (absl::Status s = executor_->EndWithoutRunning(*id, v1::Mission::CANCELLED, "cancelled before it started");
          !s.ok() && !absl::IsFailedPrecondition(s)) {
        return s;
      }
      break;
  }
  return repository_->GetMission(*id);
}


absl::StatusOr<v1::Mission> MissionService::Get(const std::string& name) {
  absl::StatusOr<std::string> id = MissionIdFromName("name", name);
  if (!id.ok()) return id.status();
  return repository_->GetMission(*id);
}

absl::StatusOr<v1::ListMissionsResponse> MissionService::List(const v1::ListMissionsRequest& request) {
  if (request.page_size() < 0) {
    return absl::InvalidArgumentError(absl::StrCat("page_size must not be negative, got ", request.page_size()));
  }
  const int page_size = request.page_size() == 0 ? limits_.default_page_size
                                                 : std::min(request.page_size(), limits_.max_page_size);
  absl::StatusOr<storage::MissionPage> page = repository_->ListMissions(page_size, request.page_token(), request.filter());
  if (!page.ok()) return page.status();
  v1::ListMissionsResponse response;
  for (v1::Mission& mission : page->missions) *response.add_missions() = std::move(mission);
  response.set_next_page_token(page->next_page_token);
  return response;
}

absl::Status MissionService::Delete(const std::string& name) {
  absl::StatusOr<std::string> id = MissionIdFromName("name", name);
  if (!id.ok()) return id.status();
  return repository_->DeleteMission(*id);
}

absl::StatusOr<std::string> MissionService::CheckWatch(const std::string& name, int64_t after_sequence) {
  absl::StatusOr<std::string> id = MissionIdFromName("name", name);
  if (!id.ok()) return id.status();
  if (absl::Status s = repository_->GetMission(*id).status(); !s.ok()) return s;
  if (after_sequence < 0) {
    return absl::InvalidArgumentError(absl::StrCat("after_sequence must not be negative, got ", after_sequence));
  }
  return id;
}

absl::StatusOr<storage::ArtifactRecord> MissionService::Artifact(const std::string& name, v1::ArtifactKind kind) {
  absl::StatusOr<std::string> id = MissionIdFromName("name", name);
  if (!id.ok()) return id.status();
  if (proto::ArtifactFileName(kind).empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("kind ", kind, " is not an artifact kind (use CLOUD_PLY, TRAJECTORY_TRUE_TUM, ...)"));
  }
  return repository_->GetArtifact(*id, kind);
}

absl::StatusOr<std::string> MissionService::LiveCloud(const std::string& name) {
  absl::StatusOr<std::string> id = MissionIdFromName("name", name);
  if (!id.ok()) return id.status();
  if (std::shared_ptr<const std::string> live = live_clouds_->Latest(*id)) return *live;
  absl::StatusOr<v1::Mission> mission = repository_->GetMission(*id);
  if (!mission.ok()) return mission.status();
  absl::StatusOr<storage::ArtifactRecord> stored = repository_->GetArtifact(*id, v1::CLOUD_PLY);
  if (!stored.ok()) return mission::PlyBytes({});  // not started yet: an empty cloud
  std::ifstream file(stored->path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

absl::StatusOr<v1::CompareMissionsResponse> MissionService::Compare(const v1::CompareMissionsRequest& request) {
  v1::CompareMissionsResponse response_message;
  v1::CompareMissionsResponse* response = &response_message;
  absl::StatusOr<std::string> source_id = MissionIdFromName("name", request.name());
  if (!source_id.ok()) return source_id.status();
  absl::StatusOr<std::string> reference_id = MissionIdFromName("reference_name", request.reference_name());
  if (!reference_id.ok()) return reference_id.status();
  if (!(request.max_correspondence_m() >= 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_correspondence_m must be >= 0 (0 = the reference's eval setting), got ", request.max_correspondence_m()));
  }
  absl::StatusOr<v1::Mission> reference = repository_->GetMission(*reference_id);
  if (!reference.ok()) return reference.status();
  std::vector<Eigen::Vector3f> clouds[2];
  const std::string* ids[2] = {&*source_id, &*reference_id};
  for (int i = 0; i < 2; ++i) {
    absl::StatusOr<storage::ArtifactRecord> artifact = repository_->GetArtifact(*ids[i], v1::CLOUD_PLY);
    if (!artifact.ok()) return artifact.status();
    absl::StatusOr<std::vector<mission::CloudPoint>> cloud = mission::ReadPlyCloud(artifact->path);
    if (!cloud.ok()) return absl::DataLossError(absl::StrCat("stored cloud of '", *ids[i], "': ", cloud.status().message()));
    for (const mission::CloudPoint& p : *cloud) clouds[i].push_back(p.position_m);
  }
  const double d_max = request.max_correspondence_m() > 0 ? request.max_correspondence_m()
                                                          : reference->spec().eval().icp_max_correspondence_m();
  absl::StatusOr<eval::IcpComparison> icp = eval::CompareClouds(clouds[0], clouds[1], d_max);
  if (!icp.ok()) return icp.status();
  response->set_icp_fitness(icp->fitness);
  response->set_pcl_mean_squared_distance_m2(icp->pcl_mean_squared_distance_m2);
  response->set_converged(icp->converged);
  response->set_source_points(icp->source_points);
  response->set_reference_points(icp->reference_points);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) response->add_transform(icp->source_to_reference(r, c));
  }
  return response_message;
}

}  // namespace uavrecon::server
