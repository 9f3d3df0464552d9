// usolver-view: a live 3D view in the browser. Receives skeletons and poses (and, with --markers,
// the marker frames they were solved from), serves the page (receivers/view: three.js, installed
// at build) over HTTP and the newest state of every subject over a WebSocket, at most 60 times a
// second: the browser draws at its own rate, and no pose is dropped here (each is counted).
#include <spdlog/spdlog.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>
#include <zmq.hpp>

#include "usolver/core/clock.hpp"
#include "usolver/core/data_dir.hpp"
#include "usolver/core/host_port.hpp"
#include "usolver/core/latency_summary.hpp"
#include "usolver/receiver/receiver.hpp"
#include "usolver/tools/stop_flags.hpp"
#include "usolver/tools/tool_main.hpp"
#include "usolver/transport/subscriber.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/wire/message_kind.hpp"

namespace {
using namespace usolver;
using nlohmann::json;
using Server = websocketpp::server<websocketpp::config::asio>;

constexpr std::uint64_t push_period_ns = 1'000'000'000 / 60;  // what a browser can draw
constexpr std::size_t latency_window = 240;                   // p99 over a subject's newest poses

// One subject as the page shows it.
struct SubjectView {
  std::vector<std::int16_t> parents;
  json joints = json::array(), markers = json::array();
  std::deque<std::uint64_t> pose_times_ns;  // the last second's, for the rate
  std::deque<double> latency_ms;
  std::optional<std::int64_t> last_frame;
  std::uint64_t poses = 0, dropped = 0;
};

// The page's files: index.html, view.js and three.js's modules, from share/usolver/view.
class Page {
 public:
  explicit Page(std::filesystem::path dir) : dir_(std::move(dir)) {
    if (!std::filesystem::exists(dir_ / "index.html") || !std::filesystem::exists(dir_ / "three.module.js"))
      throw BadInputError(dir_.string() + ": the page's files (index.html, three.module.js) are not there; build the "
                          "usolver_view_page target (it installs three.js from npm: needs npm at build time)");
  }
  // The file for a request path, or nullopt (only names below the page's folder are served).
  std::optional<std::pair<std::string, std::string>> get(std::string path) const {
    if (const auto q = path.find('?'); q != std::string::npos) path.resize(q);
    if (path == "/") path = "/index.html";
    if (path.find("..") != std::string::npos) return std::nullopt;
    const auto file = dir_ / path.substr(1);
    std::ifstream in(file, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream body;
    body << in.rdbuf();
    const auto ext = file.extension().string();
    const std::string type = ext == ".html" ? "text/html; charset=utf-8" : ext == ".js" ? "text/javascript; charset=utf-8" : "application/octet-stream";
    return std::pair{type, body.str()};
  }

 private:
  std::filesystem::path dir_;
};

HostPort parse_http(const std::string& text) {
  auto a = parse_host_port(text, "--http");
  if (a.port == 0) throw BadInputError("--http: expected ADDRESS:PORT, e.g. 127.0.0.1:8080, got '" + text + "'");
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A live 3D view of the solved skeletons in the browser.", "usolver-view"};
  ReceiverOptions options;
  std::string http = "127.0.0.1:8080", markers_endpoint, page_dir;
  double duration_s = 0;
  bool json_summary = false;
  app.add_option("--from", options.endpoint, "usolver-live's (or usolver-proxy's) endpoint to connect")->capture_default_str();
  app.add_option("--http", http, "ADDRESS:PORT the page is served on (loopback unless told otherwise)")->capture_default_str();
  app.add_option("--markers", markers_endpoint, "also draw the markers: the endpoint publishing MarkerFrames (usolver-replay's --to)");
  app.add_option("--page", page_dir, "the page's folder (default: the installed share/usolver/view)");
  add_duration_flag(app, duration_s);
  app.add_flag("--json", json_summary, "at the end, print the poses received, dropped and pushed as one JSON object on stdout");
  return tool_main(app, argc, argv, [&] {
    const Page page(page_dir.empty() ? std::filesystem::path(data_path("view")) : std::filesystem::path(page_dir));
    const auto [address, port] = parse_http(http);
    Server server;
    server.clear_access_channels(websocketpp::log::alevel::all);
    server.clear_error_channels(websocketpp::log::elevel::all);
    server.init_asio();
    server.set_reuse_addr(true);
    std::mutex clients_mutex;
    std::set<websocketpp::connection_hdl, std::owner_less<websocketpp::connection_hdl>> clients;
    server.set_http_handler([&](websocketpp::connection_hdl h) {
      auto con = server.get_con_from_hdl(h);
      if (const auto file = page.get(con->get_resource())) {
        con->set_status(websocketpp::http::status_code::ok);
        con->append_header("Content-Type", file->first);
        con->append_header("Cache-Control", "no-store");
        con->set_body(file->second);
      } else {
        con->set_status(websocketpp::http::status_code::not_found);
        con->set_body("not found\n");
      }
    });
    server.set_open_handler([&](websocketpp::connection_hdl h) {
      std::lock_guard<std::mutex> lock(clients_mutex);
      clients.insert(h);
    });
    server.set_close_handler([&](websocketpp::connection_hdl h) {
      std::lock_guard<std::mutex> lock(clients_mutex);
      clients.erase(h);
    });
    websocketpp::lib::error_code ec;
    server.listen(asio::ip::tcp::endpoint(asio::ip::make_address(address, ec), port), ec);
    if (ec) throw BindError("--http " + http + ": cannot listen: " + ec.message());
    server.start_accept();
    std::thread io([&] { server.run(); });
    spdlog::info("usolver-view: http://{}:{}/ (poses from {}{})", address, port, options.endpoint,
                 markers_endpoint.empty() ? "" : ", markers from " + markers_endpoint);

    Receiver receiver(options);
    zmq::context_t context(1);
    std::unique_ptr<Subscriber> markers;
    if (!markers_endpoint.empty())
      markers = std::make_unique<Subscriber>(context, markers_endpoint, std::vector<std::string>{topic_prefix(MessageKind::marker_frame)});
    std::map<std::string, SubjectView> subjects;
    ReceivedMessage msg;
    MarkerFrame marker_frame;
    std::uint64_t pushes = 0, last_push = 0;
    const auto start = monotonic_ns();
    while (!stop_requested()) {
      const auto now = monotonic_ns();
      if (duration_s > 0 && static_cast<double>(now - start) / 1e9 >= duration_s) break;
      // Every message that waits is taken before the next push: the receiver never falls behind.
      for (int k = 0; k < 512; ++k) {
        const auto event = receiver.poll(std::chrono::milliseconds(k == 0 ? 5 : 0));
        if (event == ReceiverEvent::none) break;
        if (event != ReceiverEvent::pose) continue;
        const auto& name = receiver.last_subject();
        const auto* pose = receiver.latest_pose(name);
        const auto* skeleton = receiver.skeleton(name);
        auto& s = subjects[name];
        ++s.poses;
        if (s.last_frame && pose->frame_number > *s.last_frame + 1 && pose->frame_number - *s.last_frame < 4096)
          s.dropped += static_cast<std::uint64_t>(pose->frame_number - *s.last_frame - 1);
        s.last_frame = pose->frame_number;
        s.pose_times_ns.push_back(monotonic_ns());
        while (!s.pose_times_ns.empty() && s.pose_times_ns.back() - s.pose_times_ns.front() > 1'000'000'000) s.pose_times_ns.pop_front();
        s.latency_ms.push_back(static_cast<double>(static_cast<std::int64_t>(pose->publish_time_ns - pose->receive_time_ns)) / 1e6);
        if (s.latency_ms.size() > latency_window) s.latency_ms.pop_front();
        if (!skeleton || skeleton->version != pose->skeleton_version) continue;
        s.parents = skeleton->parents;
        s.joints = json::array();
        for (const auto& j : pose->joints) s.joints.push_back({j.global_translation.x, j.global_translation.y, j.global_translation.z});
      }
      while (markers && markers->receive(msg, std::chrono::milliseconds(0)))
        if (decode(msg.bytes(), marker_frame) == DecodeError::none && subjects.count(marker_frame.subject)) {
          auto& m = subjects[marker_frame.subject].markers;
          m = json::array();
          for (std::size_t k = 0; k < marker_frame.positions_mm.size(); ++k)
            if (marker_frame.validity[k] == MarkerValidity::valid)
              m.push_back({marker_frame.positions_mm[k].x, marker_frame.positions_mm[k].y, marker_frame.positions_mm[k].z});
        }
      if (monotonic_ns() - last_push < push_period_ns) continue;
      last_push = monotonic_ns();
      json out = {{"subjects", json::object()}};
      std::map<std::string, std::string> calibration;
      for (const auto& [publisher, st] : receiver.statuses())
        for (const auto& c : st.calibrations) calibration[c.subject] = c.state;
      for (const auto& [name, s] : subjects) {
        if (s.joints.empty()) continue;
        const auto lat = summarize({s.latency_ms.begin(), s.latency_ms.end()});
        out["subjects"][name] = {{"frame", s.last_frame.value_or(0)}, {"joints", s.joints}, {"parents", s.parents}, {"markers", s.markers},
                                 {"rate_hz", static_cast<double>(s.pose_times_ns.size())}, {"latency_p99_ms", lat.p99},
                                 {"dropped", s.dropped}, {"calibration", calibration.count(name) ? calibration[name] : "none"}};
      }
      auto text = std::make_shared<std::string>(out.dump());
      std::lock_guard<std::mutex> lock(clients_mutex);
      for (const auto& h : clients) {
        websocketpp::lib::error_code send_error;
        server.send(h, *text, websocketpp::frame::opcode::text, send_error);
      }
      if (!clients.empty()) ++pushes;
    }
    server.stop_listening(ec);
    {
      std::lock_guard<std::mutex> lock(clients_mutex);
      for (const auto& h : clients) server.close(h, websocketpp::close::status::going_away, "usolver-view stops", ec);
    }
    server.stop();
    io.join();
    std::uint64_t poses = 0, dropped = 0;
    for (const auto& [name, s] : subjects) poses += s.poses, dropped += s.dropped;
    spdlog::info("usolver-view: {} poses of {} subject(s) received, {} dropped upstream, {} pushes to the page", poses, subjects.size(),
                 dropped, pushes);
    if (json_summary) std::printf("%s\n", json{{"poses", poses}, {"dropped", dropped}, {"subjects", subjects.size()}, {"pushes", pushes}}.dump().c_str());
    return exit_ok;
  });
}
