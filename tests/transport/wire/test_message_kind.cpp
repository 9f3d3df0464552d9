#include "usolver/wire/message_kind.hpp"

#include <gtest/gtest.h>

#include "usolver/wire/codec.hpp"

using namespace usolver;

TEST(MessageKind, IdentifiesEachKindByItsFileIdentifier) {
  Encoder enc;
  auto id = [](ByteView v) { return identify(v.data, v.size); };
  EXPECT_EQ(id(enc.encode(MarkerFrame{})), MessageKind::marker_frame);
  EXPECT_EQ(id(enc.encode(PoseFrame{})), MessageKind::pose_frame);
  EXPECT_EQ(id(enc.encode(SkeletonDefinition{})), MessageKind::skeleton_definition);
  EXPECT_EQ(id(enc.encode(StatusReport{})), MessageKind::status);
  EXPECT_EQ(identify("short", 5), MessageKind::unknown);
  EXPECT_EQ(identify("12345678", 8), MessageKind::unknown);
}

TEST(MessageKind, TopicsArePerKindAndSubject) {
  EXPECT_EQ(topic(MessageKind::pose_frame, "Bastian"), "pose/Bastian");
  EXPECT_EQ(topic_prefix(MessageKind::marker_frame), "marker/");
  EXPECT_EQ(topic(MessageKind::skeleton_definition, "x").rfind(topic_prefix(MessageKind::skeleton_definition), 0), 0u);
}
