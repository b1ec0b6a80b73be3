#include "server/stream_reactors.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace uavrecon::server {
namespace v1 = ::uavrecon::v1;

WatchReactor::WatchReactor(storage::MissionRepository* repository, EventHub* hub, std::string mission_id,
                           int64_t after_sequence, size_t queue_capacity)
    : hub_(hub), mission_id_(std::move(mission_id)), replay_(after_sequence, queue_capacity) {
  replay_.Start(*repository, *hub_, mission_id_, this, mutex_, [this](const absl::Status& history) {
    if (!history.ok()) {
      finished_ = true;
      Finish(grpc::Status(static_cast<grpc::StatusCode>(history.code()), std::string(history.message())));
      return;
    }
    SendNextLocked();
  });
}

void WatchReactor::OnLiveEvent(const v1::MissionEvent& event) {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  if (replay_.OnLive(event) && !writing_) SendNextLocked();
}

void WatchReactor::SendNextLocked() {
  if (finished_ || writing_) return;
  std::optional<v1::MissionEvent> next = replay_.queue().Pop();
  if (!next.has_value()) {
    if (replay_.queue().completion_seen()) {
      finished_ = true;
      Finish(grpc::Status::OK);
    }
    return;
  }
  in_flight_ = std::move(*next);
  writing_ = true;
  StartWrite(&in_flight_);
}

void WatchReactor::OnWriteDone(bool ok) {
  std::lock_guard lock(mutex_);
  writing_ = false;
  if (!ok) {
    if (!finished_) {
      finished_ = true;
      Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the stream was closed"));
    }
    return;
  }
  SendNextLocked();
}

void WatchReactor::OnCancel() {
  std::lock_guard lock(mutex_);
  if (!finished_ && !writing_) {
    finished_ = true;
    Finish(grpc::Status::CANCELLED);
  }
  // With a write in flight, OnWriteDone(false) follows and finishes.
}

void WatchReactor::OnDone() {
  hub_->Unsubscribe(mission_id_, this);
  delete this;
}

FileReactor::FileReactor(const storage::ArtifactRecord& artifact)
    : artifact_(artifact), file_(artifact.path, std::ios::binary), buffer_(kChunkBytes) {
  if (!file_) {
    Finish(grpc::Status(grpc::StatusCode::DATA_LOSS, absl::StrCat("the stored file of ", v1::ArtifactKind_Name(artifact.kind),
                                                                  " is missing")));
    return;
  }
  SendNext();
}

void FileReactor::SendNext() {
  const bool first = chunks_sent_ == 0;
  chunk_.Clear();
  if (first) {
    chunk_.set_total_size_bytes(artifact_.size_bytes);
    chunk_.set_sha256(artifact_.sha256);
  }
  file_.read(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  const int64_t n = std::max<int64_t>(file_.gcount(), 0);
  if (n == 0 && !first) {
    Finish(sent_bytes_ == artifact_.size_bytes
               ? grpc::Status::OK
               : grpc::Status(grpc::StatusCode::DATA_LOSS, "the stored file changed size since it was recorded"));
    return;
  }
  chunk_.set_data(buffer_.data(), static_cast<size_t>(n));
  sent_bytes_ += n;
  ++chunks_sent_;
  StartWrite(&chunk_);
}

void FileReactor::OnWriteDone(bool ok) {
  if (!ok) {
    Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the stream was closed"));
    return;
  }
  SendNext();
}

}  // namespace uavrecon::server
