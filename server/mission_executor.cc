#include "server/mission_executor.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/server_log.h"
#include "sim/mission/mission_runner.h"
#include "sim/mission/result_files.h"

namespace uavrecon::server {
namespace v1 = ::uavrecon::v1;
namespace {

// Re-sequences the runner's events for the server's history, stores and publishes them; holds
// the completion back for MissionExecutor to store with the artifacts.
class StoringObserver : public mission::MissionObserver {
 public:
  StoringObserver(storage::MissionRepository* repository, EventHub* hub, LiveClouds* live_clouds,
                  std::string mission_id)
      : repository_(repository), hub_(hub), live_clouds_(live_clouds), mission_id_(std::move(mission_id)) {}

  bool WantsMapSnapshots() const override { return live_clouds_ != nullptr; }
  void OnMapSnapshot(std::span<const mission::CloudPoint> cloud) override {
    live_clouds_->Update(mission_id_, mission::PlyBytes(cloud));
  }

  void OnEvent(const v1::MissionEvent& event) override {
    v1::MissionEvent stored = event;
    stored.set_sequence(++sequence_);
    if (stored.has_completion()) {
      completion_ = std::move(stored);
      return;
    }
    Store(stored);
  }

  void Store(const v1::MissionEvent& event) {
    const std::vector<v1::MissionEvent> one = {event};
    if (absl::Status s = repository_->AppendEvents(mission_id_, one); !s.ok()) {
      ServerLog(absl::StrCat("mission ", mission_id_, ": cannot store event ", event.sequence(), ": ", s.message()));
      return;
    }
    if (event.has_state_change()) {
      ServerLog(absl::StrCat("mission ", mission_id_, " ", v1::Mission::State_Name(event.state_change().state()), " ",
                             v1::FlightPhase_Name(event.state_change().phase()), " ", event.state_change().reason()));
    }
    hub_->Publish(mission_id_, event);
  }

  v1::MissionEvent MakeCompletion(double sim_time_s, v1::Mission::State state, const v1::MissionSummary& summary,
                                  absl::string_view error) {
    v1::MissionEvent event;
    if (completion_.has_completion()) {
      event = completion_;
    } else {
      event.set_sequence(++sequence_);
      event.set_sim_time_s(sim_time_s);
    }
    auto* completion = event.mutable_completion();
    completion->set_state(state);
    *completion->mutable_summary() = summary;
    completion->set_error(std::string(error));
    return event;
  }

  int64_t next_sequence() { return ++sequence_; }

 private:
  storage::MissionRepository* repository_;
  EventHub* hub_;
  LiveClouds* live_clouds_;
  const std::string mission_id_;
  int64_t sequence_ = 0;
  v1::MissionEvent completion_;
};

absl::StatusOr<std::vector<storage::ArtifactContent>> ArtifactsOf(const mission::MissionResult& result) {
  absl::StatusOr<std::vector<mission::ResultFileBytes>> files = mission::ResultFilesOf(result);
  if (!files.ok()) return files.status();
  std::vector<storage::ArtifactContent> artifacts;
  for (auto& file : *files) artifacts.push_back({file.kind, std::move(file.bytes)});
  return artifacts;
}

}  // namespace

void MissionExecutor::Run(const std::string& mission_id, const mission::CancelToken& cancel) {
  absl::StatusOr<v1::Mission> mission = repository_->StartAttempt(mission_id);
  if (!mission.ok()) {
    ServerLog(absl::StrCat("mission ", mission_id, " not started: ", mission.status().message()));
    return;
  }
  ServerLog(absl::StrCat("mission ", mission_id, " RUNNING (attempt ", mission->attempt_count(), ")"));
  StoringObserver observer(repository_, hub_, live_clouds_, mission_id);
  if (mission->attempt_count() > 1) {
    v1::MissionEvent note;
    note.set_sequence(observer.next_sequence());
    note.mutable_log()->set_severity(v1::LogLine::WARNING);
    note.mutable_log()->set_text(absl::StrCat("attempt ", mission->attempt_count(),
                                              ": re-running from the start after the server restarted"));
    observer.Store(note);
  }

  v1::Mission::State state = v1::Mission::FAILED;
  std::string error;
  v1::MissionSummary summary;
  std::vector<storage::ArtifactContent> artifacts;
  absl::StatusOr<v1::MissionSpec> resolved = assets_->Resolve(mission->spec(), repository_->UploadDirectory(mission_id));
  if (!resolved.ok()) {
    error = absl::StrCat("cannot start: ", resolved.status().message());
    summary.set_termination_reason(v1::INTERNAL_ERROR);
  } else {
    mission::RunOptions run_options;
    run_options.threads = mission_threads_;
    run_options.cost_limits = cost_limits_;
    run_options.mission_name = mission->name();
    // EXTERNAL: the mission offers a slot its planner attaches to (server/planner_link).
    std::shared_ptr<PlannerSlot> slot;
    if (resolved->planner().strategy() == v1::EXTERNAL && planner_links_ != nullptr) {
      slot = std::make_shared<PlannerSlot>(mission_id, resolved->planner().external(),
                                           [&cancel] { return cancel.cancelled(); });
      planner_links_->Add(slot);
      run_options.external_planner = slot.get();
    }
    absl::StatusOr<mission::MissionResult> result = mission::RunMission(*resolved, run_options, &observer, &cancel);
    if (slot != nullptr) {
      slot->Close(mission::PlannerClosingOf(result));
      planner_links_->Remove(mission_id);
    }
    if (!result.ok()) {
      error = absl::StrCat("cannot start: ", result.status().message());
      summary.set_termination_reason(v1::INTERNAL_ERROR);
    } else {
      state = result->state;
      error = result->error;
      if (state == v1::Mission::CANCELLED && shutting_down_.load()) {
        error = "the server shut down before the mission finished (grace period over)";
      }
      summary = result->summary;
      absl::StatusOr<std::vector<storage::ArtifactContent>> files = ArtifactsOf(*result);
      if (files.ok()) {
        artifacts = *std::move(files);
      } else {  // stored as a failure with its reason rather than with a half-written result
        state = v1::Mission::FAILED;
        error = absl::StrCat("cannot store the result: ", files.status().message());
        summary.set_termination_reason(v1::INTERNAL_ERROR);
      }
    }
  }
  summary.set_message(summary.message().empty() ? error : summary.message());
  const std::vector<v1::MissionEvent> completion = {observer.MakeCompletion(summary.sim_time_s(), state, summary, error)};
  absl::StatusOr<v1::Mission> finished = repository_->FinishMission(mission_id, state, error, &summary, artifacts, completion);
  if (live_clouds_ != nullptr) live_clouds_->Remove(mission_id);
  if (!finished.ok()) {
    ServerLog(absl::StrCat("mission ", mission_id, ": cannot store the result: ", finished.status().message()));
    return;
  }
  ServerLog(absl::StrFormat("mission %s %s: %s, %d points, %.1f s sim, %.1f s wall%s", mission_id,
                            v1::Mission::State_Name(state), v1::TerminationReason_Name(summary.termination_reason()),
                            summary.map_points(), summary.sim_time_s(), summary.wall_time_s(),
                            error.empty() ? "" : absl::StrCat(" (", error, ")")));
  hub_->Publish(mission_id, completion.front());
}

absl::Status MissionExecutor::EndWithoutRunning(const std::string& mission_id, v1::Mission::State state,
                                                absl::string_view reason, v1::TerminationReason termination) {
  absl::StatusOr<std::vector<v1::MissionEvent>> history = repository_->ListEvents(mission_id, 0, 1 << 30);
  if (!history.ok()) return history.status();
  v1::MissionEvent event;
  event.set_sequence(history->empty() ? 1 : history->back().sequence() + 1);
  v1::MissionSummary summary;
  summary.set_termination_reason(termination);
  summary.set_message(std::string(reason));
  const std::string error = state == v1::Mission::FAILED ? std::string(reason) : "";
  auto* completion = event.mutable_completion();
  completion->set_state(state);
  *completion->mutable_summary() = summary;
  completion->set_error(error);
  const std::vector<v1::MissionEvent> final_events = {event};
  absl::StatusOr<v1::Mission> finished = repository_->FinishMission(mission_id, state, error, &summary, {}, final_events);
  if (!finished.ok()) return finished.status();
  ServerLog(absl::StrCat("mission ", mission_id, " ", v1::Mission::State_Name(state), " before it started: ", reason));
  hub_->Publish(mission_id, event);
  return absl::OkStatus();
}

}  // namespace uavrecon::server
