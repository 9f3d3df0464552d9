// usolver-vmc: solved skeletons out as the VMC protocol (OSC over UDP), for EVMC4U (Unity), VMC4UE
// (Unreal), VMC4B (Blender) and VTuber tools: one bundle per pose of one subject.
#include <arpa/inet.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "usolver/core/clock.hpp"
#include "usolver/core/host_port.hpp"
#include "usolver/receiver/receiver.hpp"
#include "usolver/tools/stop_flags.hpp"
#include "usolver/tools/tool_main.hpp"
#include "usolver/vmc/vmc_avatar.hpp"

namespace {
using namespace usolver;

constexpr std::uint16_t vmc_port = 39539;

sockaddr_in parse_destination(const std::string& text) {
  auto [host, port] = parse_host_port(text, "--to");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  if (host == "localhost") host = "127.0.0.1";
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) throw BadInputError("--to: expected an IPv4 address, got '" + host + "'");
  a.sin_port = htons(port ? port : vmc_port);
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Sends one subject's solved poses as the VMC protocol (OSC bundles over UDP).", "usolver-vmc"};
  ReceiverOptions options;
  std::string to = "127.0.0.1:39539";
  double duration_s = 0;
  bool json = false;
  app.add_option("--from", options.endpoint, "usolver-live's (or usolver-proxy's) endpoint to connect")->capture_default_str();
  app.add_option("--to", to, "HOST[:PORT] of the VMC receiver (default port 39539)")->capture_default_str();
  app.add_option("--subject", options.subject, "the subject to send (default: the first one seen)");
  add_duration_flag(app, duration_s);
  app.add_flag("--json", json, "at the end, print poses, bundles and drops as one JSON object on stdout");
  return tool_main(app, argc, argv, [&] {
    const auto destination = parse_destination(to);
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) throw BindError("cannot make a UDP socket");
    Receiver receiver(options);
    std::string subject = options.subject;
    std::optional<VmcAvatar> avatar;
    std::uint64_t bundles = 0, send_failures = 0, without_skeleton = 0;
    const auto start = monotonic_ns();
    spdlog::info("VMC from {} to {}{}", options.endpoint, to, subject.empty() ? "" : " (subject " + subject + ")");
    while (!stop_requested()) {
      if (duration_s > 0 && static_cast<double>(monotonic_ns() - start) / 1e9 >= duration_s) break;
      if (receiver.poll(std::chrono::milliseconds(20)) != ReceiverEvent::pose) continue;
      if (subject.empty()) {
        subject = receiver.last_subject();
        spdlog::info("sending subject '{}' (the first seen; --subject chooses)", subject);
      }
      if (receiver.last_subject() != subject) continue;
      const auto* pose = receiver.latest_pose(subject);
      const auto* skeleton = receiver.skeleton(subject);
      if (!skeleton || skeleton->version != pose->skeleton_version) {
        ++without_skeleton;  // the receiver has asked for it; the next poses will have one
        continue;
      }
      if (!avatar || avatar->skeleton_version() != skeleton->version) {
        avatar.emplace(*skeleton);
        spdlog::info("subject '{}': {} bones mapped to Unity's HumanBodyBones", subject, avatar->bones().size());
      }
      const auto& b = avatar->bundle(*pose, static_cast<float>(static_cast<double>(monotonic_ns() - start) / 1e9));
      if (::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&destination), sizeof destination) ==
          static_cast<ssize_t>(b.size()))
        ++bundles;
      else
        ++send_failures;
    }
    ::close(fd);
    const auto& c = receiver.counters();
    spdlog::info("{} poses received, {} bundles sent, {} without a skeleton yet, {} send failures, {} dropped upstream", c.poses, bundles,
                 without_skeleton, send_failures, c.dropped);
    if (json)
      std::printf("%s\n", nlohmann::json{{"poses", c.poses}, {"bundles", bundles}, {"without_skeleton", without_skeleton},
                                         {"send_failures", send_failures}, {"dropped", c.dropped}, {"subject", subject}}
                              .dump()
                              .c_str());
    return exit_ok;
  });
}
