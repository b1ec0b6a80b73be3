// Server-streaming reactors of the callback API. With that API one write may be outstanding
// per stream and reactions must not block: each reactor queues its data and sends the next
// item from OnWriteDone, and always calls Finish (also after the client cancelled). Each
// reactor deletes itself in OnDone.
#ifndef UAVRECON_SERVER_STREAM_REACTORS_H_
#define UAVRECON_SERVER_STREAM_REACTORS_H_

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "server/event_hub.h"
#include "server/replay_buffer.h"
#include "storage/mission_repository.h"
#include "uavrecon/v1/service.pb.h"

namespace uavrecon::server {

// Finishes at once with `status` (a stream call refused before it started).
template <typename Message>
class RefusedStream : public grpc::ServerWriteReactor<Message> {
 public:
  explicit RefusedStream(const grpc::Status& status) { this->Finish(status); }
  void OnDone() override { delete this; }
};

// WatchMission: history after `after_sequence`, then live events, until the completion.
// A watcher hanging up only ends this stream. Events wait in a bounded WatchQueue.
class WatchReactor : public grpc::ServerWriteReactor<uavrecon::v1::MissionEvent>, public EventSubscriber {
 public:
  // Subscribes to `hub` before reading the history from `repository` (see EventHub).
  WatchReactor(storage::MissionRepository* repository, EventHub* hub, std::string mission_id, int64_t after_sequence,
               size_t queue_capacity);
  void OnLiveEvent(const uavrecon::v1::MissionEvent& event) override;
  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

 private:
  void SendNextLocked();  // requires mutex_

  EventHub* hub_;
  const std::string mission_id_;
  std::mutex mutex_;
  ReplayBuffer replay_;
  uavrecon::v1::MissionEvent in_flight_;
  bool writing_ = false;
  bool finished_ = false;
};

// DownloadCloud / DownloadArtifact: a file in chunks of `chunk_bytes`; the first chunk carries
// the total size and SHA-256 recorded in storage.
class FileReactor : public grpc::ServerWriteReactor<uavrecon::v1::FileChunk> {
 public:
  static constexpr size_t kChunkBytes = 64 * 1024;
  explicit FileReactor(const storage::ArtifactRecord& artifact);
  void OnWriteDone(bool ok) override;
  void OnCancel() override {}
  void OnDone() override { delete this; }

 private:
  void SendNext();

  storage::ArtifactRecord artifact_;
  std::ifstream file_;
  int64_t sent_bytes_ = 0;
  int64_t chunks_sent_ = 0;
  uavrecon::v1::FileChunk chunk_;
  std::vector<char> buffer_;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_STREAM_REACTORS_H_
