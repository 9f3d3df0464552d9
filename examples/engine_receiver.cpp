// An engine-style integration of usolver::receiver: a 60 Hz game loop that drains the network
// each tick, then drives one character per subject from its latest pose. Build target
// usolver-example-receiver; run it next to scripts/demo.sh or usolver-live.
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "usolver/receiver/receiver.hpp"

namespace {

// The engine side: a character's bones, set from parent-local transforms each frame.
struct Character {
  std::vector<usolver::JointPose> bones;
  std::int64_t frame = -1;
};

}  // namespace

int main(int argc, char** argv) {
  usolver::ReceiverOptions options;
  if (argc > 1) options.endpoint = argv[1];  // default tcp://127.0.0.1:5551
  const double seconds = argc > 2 ? std::stod(argv[2]) : 0;  // 0 = forever
  usolver::Receiver receiver(options);
  std::map<std::string, Character> characters;
  const auto tick = std::chrono::microseconds(16667);
  const auto start = std::chrono::steady_clock::now();
  auto next_tick = start, next_report = start;
  while (seconds <= 0 || std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds)) {
    // 1. Network: handle everything that arrived since the last tick, without blocking.
    while (receiver.poll(std::chrono::milliseconds(0)) != usolver::ReceiverEvent::none) {
    }
    // 2. Animation: every subject whose skeleton is known drives its character.
    for (const auto& subject : receiver.subjects()) {
      const auto* skeleton = receiver.skeleton(subject);
      const auto* pose = receiver.latest_pose(subject);
      if (!skeleton || !pose || pose->skeleton_version != skeleton->version) continue;  // wait for the hierarchy
      auto& character = characters[subject];
      character.bones = pose->joints;  // in skeleton->profile units and axes: nothing to guess
      character.frame = pose->frame_number;
    }
    // 3. Once a second, what a developer would look at.
    if (std::chrono::steady_clock::now() >= next_report) {
      for (const auto& [subject, character] : characters) {
        const auto* s = receiver.skeleton(subject);
        const auto& root = character.bones.front().global_translation;
        std::printf("%s frame %lld: %zu bones (%s, %s up, %s-handed), root at %.1f %.1f %.1f %s\n", subject.c_str(),
                    static_cast<long long>(character.frame), character.bones.size(), s->profile.c_str(),
                    s->up_axis.c_str(), s->handedness.c_str(), root.x, root.y, root.z, s->length_unit.c_str());
      }
      const auto& c = receiver.counters();
      std::printf("received %llu poses, %llu dropped, %llu publisher restarts\n", static_cast<unsigned long long>(c.poses),
                  static_cast<unsigned long long>(c.dropped), static_cast<unsigned long long>(c.publisher_restarts));
      std::fflush(stdout);
      next_report += std::chrono::seconds(1);
    }
    next_tick += tick;
    std::this_thread::sleep_until(next_tick);
  }
  return 0;
}
