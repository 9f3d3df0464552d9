// usolver-record: writes every message of a stream to a recording.
#include <spdlog/spdlog.h>

#include <zmq.hpp>

#include "usolver/replay/recording.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/transport/subscriber.hpp"
#include "usolver/tools/curve_flags.hpp"
#include "usolver/tools/stop_flags.hpp"
#include "usolver/tools/tool_main.hpp"

int main(int argc, char** argv) {
  using namespace usolver;
  CLI::App app{"Records every message of a usolver stream, exactly as received.", "usolver-record"};
  std::string endpoint = "tcp://127.0.0.1:5551", output;
  double duration_s = 0, idle_s = 0;
  std::uint64_t count = 0;
  app.add_option("--from", endpoint, "endpoint to connect")->capture_default_str();
  app.add_option("-o,--output", output, "recording file to write")->required();
  add_duration_flag(app, duration_s);
  add_count_and_idle_flags(app, count, idle_s, "messages");
  CurveFlags curve;
  curve.add_client_flags(app);
  return tool_main(app, argc, argv, [&] {
    zmq::context_t context(1);
    Subscriber sub(context, endpoint, {""}, curve.security());
    RecordingWriter writer(output);
    ReceivedMessage msg;
    const auto start = monotonic_ns();
    std::uint64_t last_message = 0;
    while (!stop_requested()) {
      const auto now = monotonic_ns();
      if (duration_s > 0 && static_cast<double>(now - start) / 1e9 >= duration_s) break;
      if (idle_s > 0 && last_message && static_cast<double>(now - last_message) / 1e9 >= idle_s) break;
      if (!sub.receive(msg, std::chrono::milliseconds(20))) continue;
      last_message = monotonic_ns();
      writer.write({msg.receive_time_ns, msg.topic, msg.payload});
      if (count && writer.count() >= count) break;
    }
    writer.flush();
    spdlog::info("wrote {} messages to {}", writer.count(), output);
    return exit_ok;
  });
}
