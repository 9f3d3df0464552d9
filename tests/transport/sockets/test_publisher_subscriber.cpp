#include <gtest/gtest.h>

#include <thread>
#include <zmq.hpp>

#include "usolver/core/errors.hpp"
#include "usolver/transport/publisher.hpp"
#include "usolver/transport/subscriber.hpp"

using namespace usolver;
using namespace std::chrono_literals;

TEST(PublisherSubscriber, TopicFilteredDeliveryAndLateJoinerSignal) {
  zmq::context_t ctx(1);
  Publisher pub(ctx, "inproc://pubsub-test");
  Subscriber sub(ctx, "inproc://pubsub-test", {"pose/"});
  int joined = 0;
  for (int i = 0; i < 200 && joined == 0; ++i) {
    joined += pub.take_new_subscriptions();
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(joined, 1);
  const std::uint8_t payload[] = {1, 2, 3};
  ASSERT_TRUE(pub.send("marker/a", {payload, 3}));
  ASSERT_TRUE(pub.send("pose/a", {payload, 3}));
  ReceivedMessage m;
  ASSERT_TRUE(sub.receive(m, 1000ms));
  EXPECT_EQ(m.topic, "pose/a");  // the marker message was filtered out
  EXPECT_EQ(m.payload, std::vector<std::uint8_t>(payload, payload + 3));
  EXPECT_GT(m.receive_time_ns, 0u);
  EXPECT_FALSE(sub.receive(m, 10ms));  // a timeout is a value, not an exception
}

TEST(PublisherSubscriber, BindFailureNamesTheEndpoint) {
  zmq::context_t ctx(1);
  Publisher first(ctx, "inproc://taken");
  try {
    Publisher second(ctx, "inproc://taken");
    FAIL() << "expected BindError";
  } catch (const BindError& e) {
    EXPECT_NE(std::string(e.what()).find("inproc://taken"), std::string::npos);
  }
  EXPECT_THROW(Publisher(ctx, "nonsense://x"), BindError);
}

// A message of other than two parts is counted as such, for the reader to refuse (issue 21: a
// 3-part message used to be solved as if it were ours).
TEST(PublisherSubscriber, TheNumberOfPartsIsReported) {
  zmq::context_t ctx(1);
  zmq::socket_t raw(ctx, zmq::socket_type::pub);
  raw.bind("inproc://parts-test");
  Subscriber sub(ctx, "inproc://parts-test", {""});
  std::this_thread::sleep_for(100ms);
  const std::string topic = "marker/a", payload = "xyz", extra = "!";
  raw.send(zmq::buffer(topic), zmq::send_flags::sndmore);
  raw.send(zmq::buffer(payload), zmq::send_flags::sndmore);
  raw.send(zmq::buffer(extra), zmq::send_flags::none);
  raw.send(zmq::buffer(topic), zmq::send_flags::sndmore);
  raw.send(zmq::buffer(payload), zmq::send_flags::none);
  ReceivedMessage m;
  ASSERT_TRUE(sub.receive(m, 1000ms));
  EXPECT_EQ(m.parts, 3);
  ASSERT_TRUE(sub.receive(m, 1000ms));
  EXPECT_EQ(m.parts, 2);
  EXPECT_EQ(m.topic, topic);
}
