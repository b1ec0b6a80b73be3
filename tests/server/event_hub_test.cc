#include "server/event_hub.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace uavrecon::server {
namespace {
namespace v1 = ::uavrecon::v1;

v1::MissionEvent Event(int64_t sequence) {
  v1::MissionEvent event;
  event.set_sequence(sequence);
  return event;
}

class Recorder : public EventSubscriber {
 public:
  void OnLiveEvent(const v1::MissionEvent& event) override {
    std::lock_guard lock(mutex_);
    sequences_.push_back(event.sequence());
  }
  std::vector<int64_t> sequences() {
    std::lock_guard lock(mutex_);
    return sequences_;
  }

 private:
  std::mutex mutex_;
  std::vector<int64_t> sequences_;
};

TEST(EventHubTest, DeliversToEverySubscriberOfThatMissionOnlyInOrder) {
  EventHub hub;
  Recorder a1, a2, b;
  hub.Subscribe("a", &a1);
  hub.Subscribe("a", &a2);
  hub.Subscribe("b", &b);
  EXPECT_EQ(hub.SubscriberCount("a"), 2);
  EXPECT_EQ(hub.SubscriberCount("b"), 1);
  EXPECT_EQ(hub.SubscriberCount("c"), 0);
  hub.Publish("a", Event(1));
  hub.Publish("b", Event(7));
  hub.Publish("a", Event(2));
  hub.Publish("c", Event(9));  // nobody listens: dropped
  EXPECT_EQ(a1.sequences(), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(a2.sequences(), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(b.sequences(), (std::vector<int64_t>{7}));
}

// Live delivery only: events published before a subscriber came are not replayed to it (the
// watcher reads them from the store, see ReplayBuffer).
TEST(EventHubTest, ASubscriberSeesOnlyEventsPublishedWhileSubscribed) {
  EventHub hub;
  Recorder early, late;
  hub.Subscribe("a", &early);
  hub.Publish("a", Event(1));
  hub.Subscribe("a", &late);
  hub.Publish("a", Event(2));
  hub.Unsubscribe("a", &early);
  hub.Publish("a", Event(3));
  EXPECT_EQ(early.sequences(), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(late.sequences(), (std::vector<int64_t>{2, 3}));
  hub.Unsubscribe("a", &late);
  EXPECT_EQ(hub.SubscriberCount("a"), 0);
}

TEST(EventHubTest, UnsubscribingWhatIsNotSubscribedChangesNothing) {
  EventHub hub;
  Recorder a, stranger;
  hub.Unsubscribe("a", &a);  // no such mission
  hub.Subscribe("a", &a);
  hub.Unsubscribe("a", &stranger);
  hub.Unsubscribe("b", &a);  // subscribed to another mission
  EXPECT_EQ(hub.SubscriberCount("a"), 1);
  hub.Publish("a", Event(1));
  EXPECT_EQ(a.sequences(), (std::vector<int64_t>{1}));
  EXPECT_TRUE(stranger.sequences().empty());
}

// The contract a watcher relies on to delete itself: once Unsubscribe returns, no Publish on
// another thread may still be calling it.
class DestroyedCheck : public EventSubscriber {
 public:
  void OnLiveEvent(const v1::MissionEvent&) override {
    if (destroyed.load()) called_after_destroyed.store(true);
    calls.fetch_add(1);
  }
  std::atomic<bool> destroyed{false};
  std::atomic<bool> called_after_destroyed{false};
  std::atomic<int> calls{0};
};

TEST(EventHubTest, AfterUnsubscribeReturnsTheSubscriberIsNeverCalled) {
  EventHub hub;
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    for (int64_t i = 1; !stop.load(); ++i) hub.Publish("a", Event(i));
  });
  for (int round = 0; round < 200; ++round) {
    DestroyedCheck subscriber;
    hub.Subscribe("a", &subscriber);
    while (subscriber.calls.load() == 0) std::this_thread::yield();
    hub.Unsubscribe("a", &subscriber);
    subscriber.destroyed.store(true);
    const int calls = subscriber.calls.load();
    std::this_thread::yield();
    EXPECT_FALSE(subscriber.called_after_destroyed.load()) << "round " << round;
    EXPECT_EQ(subscriber.calls.load(), calls) << "round " << round;
  }
  stop.store(true);
  publisher.join();
}

}  // namespace
}  // namespace uavrecon::server
