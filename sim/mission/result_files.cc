#include "sim/mission/result_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

#include <Eigen/Geometry>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "proto/json.h"
#include "sim/mission/result_folder.h"
#include "google/protobuf/util/json_util.h"

namespace uavrecon::mission {
namespace {

namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;

void AppendLittleEndian(std::string* out, const void* value, size_t size) {
  // x86-64 and arm64 are little-endian; PLY's binary_little_endian matches memory order.
  out->append(static_cast<const char*>(value), size);
}

}  // namespace

absl::Status WriteFileAtomically(const fs::path& path, const std::string& bytes) {
  const fs::path temporary = path.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return absl::InternalError(absl::StrCat("cannot create ", temporary.string(), ": ", std::strerror(errno)));
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      return absl::InternalError(absl::StrCat("cannot write ", temporary.string(), ": ", reason));
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    return absl::InternalError(absl::StrCat("cannot flush ", temporary.string(), ": ", std::strerror(errno)));
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) return absl::InternalError(absl::StrCat("cannot rename to ", path.string(), ": ", error.message()));
  return absl::OkStatus();
}

std::string PlyBytes(std::span<const CloudPoint> cloud) {
  std::string out = absl::StrCat(
      "ply\nformat binary_little_endian 1.0\ncomment uavrecon SLAM map, world frame, metres\n"
      "element vertex ", cloud.size(),
      "\nproperty float x\nproperty float y\nproperty float z\nproperty int observations\nend_header\n");
  out.reserve(out.size() + cloud.size() * 16);
  for (const CloudPoint& p : cloud) {
    AppendLittleEndian(&out, p.position_m.data(), 3 * sizeof(float));
    const int32_t observations = p.observations;
    AppendLittleEndian(&out, &observations, sizeof(observations));
  }
  return out;
}

std::string DenseCloudPlyBytes(const dense::DenseCloud& cloud) {
  std::string out = absl::StrCat(
      "ply\nformat binary_little_endian 1.0\ncomment uavrecon dense model (TSDF surface), world frame, metres\n"
      "element vertex ", cloud.points_m.size(),
      "\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\nend_header\n");
  out.reserve(out.size() + cloud.points_m.size() * 24);
  for (size_t i = 0; i < cloud.points_m.size(); ++i) {
    AppendLittleEndian(&out, cloud.points_m[i].data(), 3 * sizeof(float));
    AppendLittleEndian(&out, cloud.normals[i].data(), 3 * sizeof(float));
  }
  return out;
}

std::string MeshPlyBytes(const dense::DenseMesh& mesh) {
  std::string out = absl::StrCat(
      "ply\nformat binary_little_endian 1.0\ncomment uavrecon dense model (TSDF, marching cubes), world frame, metres\n"
      "element vertex ", mesh.vertices_m.size(),
      "\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "element face ", mesh.triangles.size(), "\nproperty list uchar int vertex_indices\nend_header\n");
  out.reserve(out.size() + mesh.vertices_m.size() * 24 + mesh.triangles.size() * 13);
  for (size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    AppendLittleEndian(&out, mesh.vertices_m[i].data(), 3 * sizeof(float));
    const Eigen::Vector3f n = i < mesh.normals.size() ? mesh.normals[i] : Eigen::Vector3f::UnitZ();
    AppendLittleEndian(&out, n.data(), 3 * sizeof(float));
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const uint8_t corners = 3;
    AppendLittleEndian(&out, &corners, 1);
    const int32_t v[3] = {t[0], t[1], t[2]};
    AppendLittleEndian(&out, v, sizeof(v));
  }
  return out;
}

std::string TumBytes(std::span<const TimedPose> trajectory) {
  std::string out;
  for (const TimedPose& pose : trajectory) {
    const Eigen::Quaterniond q(pose.T_world_camera.linear());
    const Eigen::Vector3d& p = pose.T_world_camera.translation();
    absl::StrAppendFormat(&out, "%.6f %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", pose.timestamp_s, p.x(), p.y(), p.z(),
                          q.x(), q.y(), q.z(), q.w());
  }
  return out;
}

std::string MetricsCsvBytes(std::span<const uavrecon::v1::MetricsSample> metrics) {
  std::string out =
      "sim_time_s,map_points,recall,precision,f_score,ate_rmse_m,path_length_m,energy_j,phase,"
      "tracking_state,keyframes,pending_nbvs,true_x_m,true_y_m,true_z_m,dense_points,dense_recall,"
      "dense_precision,dense_f_score\n";
  for (const auto& s : metrics) {
    absl::StrAppendFormat(&out, "%.3f,%d,%.6f,%.6f,%.6f,%.6f,%.4f,%.2f,%s,%s,%d,%d,%.5f,%.5f,%.5f,%d,%.6f,%.6f,%.6f\n",
                          s.sim_time_s(),
                          s.map_points(), s.recall(), s.precision(), s.f_score(), s.ate_rmse_m(), s.path_length_m(),
                          s.energy_j(), uavrecon::v1::FlightPhase_Name(s.phase()),
                          uavrecon::v1::TrackingState_Name(s.tracking_state()), s.keyframes(), s.pending_nbvs(),
                          s.true_pose().position_m().x(), s.true_pose().position_m().y(),
                          s.true_pose().position_m().z(), s.dense_points(), s.dense_recall(), s.dense_precision(),
                          s.dense_f_score());
  }
  return out;
}

std::string NbvsCsvBytes(std::span<const uavrecon::v1::NbvPlan> plans) {
  std::string out = "round,x_m,y_m,z_m,yaw_deg,pitch_deg,voxel_x_m,voxel_y_m,voxel_z_m,voxel_points\n";
  for (const auto& plan : plans) {
    for (const auto& v : plan.views()) {
      absl::StrAppendFormat(&out, "%d,%.4f,%.4f,%.4f,%.3f,%.3f,%.4f,%.4f,%.4f,%d\n", plan.round(), v.position_m().x(),
                            v.position_m().y(), v.position_m().z(), v.yaw_deg(), v.pitch_deg(), v.voxel_centroid_m().x(),
                            v.voxel_centroid_m().y(), v.voxel_centroid_m().z(), v.voxel_points());
    }
  }
  return out;
}

absl::StatusOr<std::string> SummaryJsonBytes(const uavrecon::v1::MissionSummary& summary) {
  return proto::MessageToJson(summary, proto::JsonStyle::kDocument);
}

absl::StatusOr<std::vector<ResultFileBytes>> ResultFilesOf(const MissionResult& result) {
  absl::StatusOr<std::string> summary = SummaryJsonBytes(result.summary);
  if (!summary.ok()) return summary.status();
  std::vector<ResultFileBytes> files = {
      {v1::CLOUD_PLY, PlyBytes(result.cloud)},
      {v1::TRAJECTORY_TRUE_TUM, TumBytes(result.true_trajectory)},
      {v1::TRAJECTORY_ESTIMATED_TUM, TumBytes(result.estimated_trajectory)},
      {v1::METRICS_CSV, MetricsCsvBytes(result.metrics)},
      {v1::NBVS_CSV, NbvsCsvBytes(result.nbv_plans)},
  };
  if (result.summary.dense_keyframes() > 0) {  // the dense model ran and saw something
    files.push_back({v1::DENSE_CLOUD_PLY, DenseCloudPlyBytes(result.dense_cloud)});
    files.push_back({v1::MESH_PLY, MeshPlyBytes(result.dense_mesh)});
  }
  files.push_back({v1::SUMMARY_JSON, *std::move(summary)});
  return files;
}

absl::Status WriteResultDirectory(const fs::path& dir, const MissionResult& result) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) return absl::InternalError(absl::StrCat("cannot create ", dir.string(), ": ", error.message()));
  absl::StatusOr<std::vector<ResultFileBytes>> files = ResultFilesOf(result);
  if (!files.ok()) return files.status();
  for (const auto& [kind, bytes] : *files) {
    if (absl::Status s = WriteFileAtomically(dir / ResultFileName(kind), bytes); !s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<CloudPoint>> ReadPlyCloud(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot open PLY file ", path.string()));
  return ParsePlyCloud(file, path.string());
}

absl::StatusOr<std::vector<CloudPoint>> ParsePlyCloudBytes(const std::string& bytes, const std::string& name) {
  std::istringstream file(bytes, std::ios::binary);
  return ParsePlyCloud(file, name);
}

absl::StatusOr<std::vector<CloudPoint>> ParsePlyCloud(std::istream& file, const std::string& name) {
  auto invalid = [&](const std::string& why) { return absl::InvalidArgumentError(absl::StrCat(name, ": ", why)); };
  std::string line;
  if (!std::getline(file, line) || line != "ply") return invalid("not a PLY file (no 'ply' magic)");
  bool binary = false;
  int64_t vertices = -1;
  bool in_vertex = false;
  struct Property {
    std::string name, type;
  };
  std::vector<Property> properties;
  while (std::getline(file, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") break;
    std::vector<std::string> words = absl::StrSplit(line, ' ', absl::SkipEmpty());
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "format") {
      if (words.size() < 2) return invalid("bad format line");
      if (words[1] == "binary_little_endian") binary = true;
      else if (words[1] != "ascii") return invalid(absl::StrCat("unsupported format ", words[1]));
    } else if (words[0] == "element") {
      if (words.size() != 3) return invalid("bad element line");
      in_vertex = words[1] == "vertex";
      if (in_vertex && !absl::SimpleAtoi(words[2], &vertices)) return invalid("bad vertex count");
      if (in_vertex && (vertices < 0 || vertices > 100000000)) return invalid("vertex count out of range");
    } else if (words[0] == "property" && in_vertex) {
      if (words.size() != 3) return invalid("list or malformed vertex property");
      properties.push_back({words[2], words[1]});
    }
  }
  if (line != "end_header") return invalid("header has no end_header");
  if (vertices < 0) return invalid("no vertex element");
  auto size_of = [](const std::string& type) -> int {
    if (type == "float" || type == "float32" || type == "int" || type == "int32" || type == "uint" || type == "uint32") return 4;
    if (type == "double" || type == "float64") return 8;
    if (type == "uchar" || type == "uint8" || type == "char" || type == "int8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    return 0;
  };
  int x = -1, y = -1, z = -1, obs = -1;
  size_t record = 0;
  std::vector<size_t> offsets;
  for (size_t i = 0; i < properties.size(); ++i) {
    const int size = size_of(properties[i].type);
    if (size == 0) return invalid(absl::StrCat("unsupported property type ", properties[i].type));
    offsets.push_back(record);
    record += size;
    if (properties[i].name == "x") x = static_cast<int>(i);
    if (properties[i].name == "y") y = static_cast<int>(i);
    if (properties[i].name == "z") z = static_cast<int>(i);
    if (properties[i].name == "observations") obs = static_cast<int>(i);
  }
  if (x < 0 || y < 0 || z < 0) return invalid("vertex has no x, y and z");
  auto read_value = [&](const char* base, int i) -> double {
    const char* p = base + offsets[i];
    const std::string& type = properties[i].type;
    if (type == "float" || type == "float32") { float v; std::memcpy(&v, p, 4); return v; }
    if (type == "double" || type == "float64") { double v; std::memcpy(&v, p, 8); return v; }
    if (type == "int" || type == "int32") { int32_t v; std::memcpy(&v, p, 4); return v; }
    if (type == "uint" || type == "uint32") { uint32_t v; std::memcpy(&v, p, 4); return v; }
    if (type == "short" || type == "int16") { int16_t v; std::memcpy(&v, p, 2); return v; }
    if (type == "ushort" || type == "uint16") { uint16_t v; std::memcpy(&v, p, 2); return v; }
    if (type == "char" || type == "int8") return static_cast<int8_t>(*p);
    return static_cast<uint8_t>(*p);
  };
  std::vector<CloudPoint> cloud;
  cloud.reserve(static_cast<size_t>(vertices));
  if (binary) {
    std::string buffer(record, '\0');
    for (int64_t v = 0; v < vertices; ++v) {
      if (!file.read(buffer.data(), static_cast<std::streamsize>(record))) {
        return invalid(absl::StrCat("truncated: ", v, " of ", vertices, " vertices"));
      }
      CloudPoint point;
      point.position_m = Eigen::Vector3f(read_value(buffer.data(), x), read_value(buffer.data(), y), read_value(buffer.data(), z));
      point.observations = obs >= 0 ? static_cast<int>(read_value(buffer.data(), obs)) : 0;
      cloud.push_back(point);
    }
  } else {
    for (int64_t v = 0; v < vertices; ++v) {
      if (!std::getline(file, line)) return invalid(absl::StrCat("truncated: ", v, " of ", vertices, " vertices"));
      std::vector<std::string> words = absl::StrSplit(line, ' ', absl::SkipEmpty());
      if (words.size() < properties.size()) return invalid(absl::StrCat("vertex ", v, " has too few values"));
      double values[4] = {0, 0, 0, 0};
      const int wanted[4] = {x, y, z, obs};
      for (int k = 0; k < 4; ++k) {
        if (wanted[k] >= 0 && !absl::SimpleAtod(words[wanted[k]], &values[k])) {
          return invalid(absl::StrCat("vertex ", v, " has a value that is not a number"));
        }
      }
      cloud.push_back({Eigen::Vector3f(values[0], values[1], values[2]), static_cast<int>(values[3])});
    }
  }
  return cloud;
}

absl::StatusOr<uavrecon::v1::MissionSummary> ReadSummaryJson(const fs::path& path) {
  std::ifstream file(path);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot open ", path.string()));
  std::ostringstream text;
  text << file.rdbuf();
  return ParseSummaryJson(text.str(), path.string());
}

absl::StatusOr<uavrecon::v1::MissionSummary> ParseSummaryJson(const std::string& text, const std::string& name) {
  if (absl::Status depth = proto::CheckJsonDepth(text, name); !depth.ok()) return depth;
  uavrecon::v1::MissionSummary summary;
  const auto status = google::protobuf::util::JsonStringToMessage(text, &summary);
  if (!status.ok()) return absl::InvalidArgumentError(absl::StrCat(name, ": ", status.message().as_string()));
  return summary;
}

std::vector<v1::MetricsSample> ParseMetricsCsv(const std::string& text) {
  std::vector<v1::MetricsSample> metrics;
  bool header = true;
  // Columns read by name: files written before the dense model have no dense ones.
  using DoubleSetter = void (v1::MetricsSample::*)(double);
  const std::pair<const char*, DoubleSetter> kByName[] = {
      {"dense_recall", &v1::MetricsSample::set_dense_recall},
      {"dense_precision", &v1::MetricsSample::set_dense_precision},
      {"path_length_m", &v1::MetricsSample::set_path_length_m},
  };
  int columns[std::size(kByName)];
  std::fill(std::begin(columns), std::end(columns), -1);
  int dense_points_column = -1;
  for (absl::string_view line : absl::StrSplit(text, '\n', absl::SkipEmpty())) {
    const std::vector<std::string> cells = absl::StrSplit(line, ',');
    if (header) {
      header = false;
      for (int i = 0; i < static_cast<int>(cells.size()); ++i) {
        if (cells[i] == "dense_points") dense_points_column = i;
        for (size_t k = 0; k < std::size(kByName); ++k) {
          if (cells[i] == kByName[k].first) columns[k] = i;
        }
      }
      continue;
    }
    double t = 0, recall = 0, precision = 0;
    int64_t points = 0;
    if (cells.size() < 4 || !absl::SimpleAtod(cells[0], &t) || !absl::SimpleAtoi(cells[1], &points) ||
        !absl::SimpleAtod(cells[2], &recall) || !absl::SimpleAtod(cells[3], &precision)) {
      continue;
    }
    v1::MetricsSample sample;
    sample.set_sim_time_s(t);
    sample.set_map_points(points);
    sample.set_recall(recall);
    sample.set_precision(precision);
    int64_t count = 0;
    if (dense_points_column >= 0 && dense_points_column < static_cast<int>(cells.size()) &&
        absl::SimpleAtoi(cells[dense_points_column], &count)) {
      sample.set_dense_points(count);
    }
    for (size_t k = 0; k < std::size(kByName); ++k) {
      double value = 0;
      if (columns[k] >= 0 && columns[k] < static_cast<int>(cells.size()) && absl::SimpleAtod(cells[columns[k]], &value)) {
        (sample.*kByName[k].second)(value);
      }
    }
    metrics.push_back(sample);
  }
  return metrics;
}

uavrecon::v1::Mission::State MissionStateFor(uavrecon::v1::TerminationReason reason) {
  switch (reason) {
    case uavrecon::v1::COLLISION:
    case uavrecon::v1::SLAM_LOST:
    case uavrecon::v1::MAX_WALL_TIME:
    case uavrecon::v1::INTERNAL_ERROR: return uavrecon::v1::Mission::FAILED;
    case uavrecon::v1::CANCELLED_BY_USER: return uavrecon::v1::Mission::CANCELLED;
    default: return uavrecon::v1::Mission::SUCCEEDED;
  }
}

}  // namespace uavrecon::mission
