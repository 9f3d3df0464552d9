// End to end with capture systems' own protocols, on loopback: usolver-replay serving NatNet and
// QTM RT into usolver-live, Qualisys' npm client qualisys-rt reading usolver-replay's QTM server,
// usolver-ingest on a real Motive capture, and a silent capture system in Status and usolver-listen.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "process.hpp"
#include "test_paths.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/replay/c3d_writer.hpp"

using namespace usolver;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

std::string tool(const std::string& verb) { return (test::bin_dir() / ("usolver-" + verb)).string(); }
std::string demo_capture() { return (test::source_dir() / "replay/data/cmu_01_01.c3d").string(); }
std::string free_port() {
  const auto e = test::free_loopback_endpoint();  // tcp://127.0.0.1:PORT; the UDP port of that number is as free
  return e.substr(e.rfind(':') + 1);
}

// usolver-replay --serve SERVE of the whole demo take at twice real time into usolver-live --in URL.
nlohmann::json live_on_served_take(const test::ScratchDir& dir, const std::string& serve, const std::string& port,
                                   const std::string& url) {
  test::Process replay(tool("replay"), {demo_capture(), "--serve", serve, "--port", port, "--rate", "2", "--wait", "20"},
                       dir / "replay.out", dir / "replay.err");
  test::Process live(tool("live"), {"--in", url, "--out", "ipc://" + (dir / "out.ipc"), "--json"}, dir / "live.out", dir / "live.err");
  EXPECT_EQ(replay.wait(60s), 0) << replay.err();
  std::this_thread::sleep_for(500ms);  // the last frames through the solver
  live.signal(SIGINT);
  EXPECT_EQ(live.wait(10s), 0) << live.err();
  return nlohmann::json::parse(live.out(), nullptr, false);
}

}  // namespace

TEST(CaptureSystems, LiveSolvesEveryFrameUsolverReplayServesOverNatNet) {
  test::ScratchDir dir;
  const auto port = free_port();
  const auto r = live_on_served_take(dir, "natnet", port, "natnet://127.0.0.1:" + port + "?data_port=0");
  ASSERT_TRUE(r.is_object()) << r;
  EXPECT_EQ(r["frames_in"].get<int>(), 2751) << r.dump();
  EXPECT_EQ(r["poses_out"].get<int>(), 2751) << r.dump();
  for (const char* key : {"skipped", "dropped", "rejected", "duplicates", "solve_failures"}) EXPECT_EQ(r[key].get<int>(), 0) << key;
}

TEST(CaptureSystems, LiveSolvesEveryFrameUsolverReplayServesOverQtm) {
  test::ScratchDir dir;
  const auto port = free_port();
  const auto r = live_on_served_take(dir, "qtm", port, "qtm://127.0.0.1:" + port);
  ASSERT_TRUE(r.is_object()) << r;
  EXPECT_EQ(r["frames_in"].get<int>(), 2751) << r.dump();
  EXPECT_EQ(r["poses_out"].get<int>(), 2751) << r.dump();
  for (const char* key : {"skipped", "dropped", "rejected", "duplicates", "solve_failures"}) EXPECT_EQ(r[key].get<int>(), 0) << key;
}

// Qualisys' own JavaScript client, installed from the npm registry into the build folder, reads
// frames 40-279 of the demo take from usolver-replay --serve qtm: the C3D's positions, NaN as null.
TEST(CaptureSystems, QualisysRtReadsThePositionsTheC3dHolds) {
  const auto modules = test::bin_dir().parent_path() / "npm-peers/node_modules";
  if (!fs::exists(modules / "qualisys-rt/package.json")) {
    const auto npm = test::run_to_end("/usr/bin/env", {"npm", "install", "--prefix", (modules.parent_path()).string(), "--no-audit",
                                                       "--no-fund", "qualisys-rt@0.3.1"},
                                      (test::bin_dir().parent_path() / "npm-install.out").string(),
                                      (test::bin_dir().parent_path() / "npm-install.err").string(), 300s);
    ASSERT_EQ(npm.rc, 0) << "npm install qualisys-rt failed (the test needs node, npm and the npm registry): " << npm.err;
  }
  test::ScratchDir dir;
  const auto port = free_port();
  test::Process replay(tool("replay"), {demo_capture(), "--serve", "qtm", "--port", port, "--start", "40", "--end", "279", "--wait", "30"},
                       dir / "replay.out", dir / "replay.err");
  const auto peer = test::run_to_end("/usr/bin/env", {"node", (test::source_dir() / "tests/tools/peers/qualisys_rt_peer.js").string(),
                                                      modules.string(), port, "240"},
                                     dir / "node.out", dir / "node.err", 90s);
  ASSERT_EQ(peer.rc, 0) << peer.err;
  EXPECT_EQ(replay.wait(30s), 0) << replay.err();
  const auto take = read_c3d(demo_capture());
  std::istringstream lines(peer.out);
  std::string line;
  std::getline(lines, line);
  const auto labels = nlohmann::json::parse(line)["labels"];
  ASSERT_EQ(labels.size(), static_cast<std::size_t>(take.point_count));  // qualisys-rt camel-cases the names it reads
  int frames = 0;
  while (std::getline(lines, line)) {
    const auto f = nlohmann::json::parse(line);
    const auto n = f["frame"].get<std::int64_t>();
    ASSERT_EQ(n, 40 + frames) << "frames in order, none lost";
    const auto index = static_cast<std::size_t>(n - take.first_frame);
    for (std::size_t k = 0; k < static_cast<std::size_t>(take.point_count); ++k) {
      const auto at = index * take.point_count + k;
      const auto& m = f["markers"][k];
      if (!take.valid[at]) {
        ASSERT_TRUE(m.is_null()) << n << " " << k;
        continue;
      }
      for (int a = 0; a < 3; ++a) ASSERT_NEAR(m[a].get<double>(), take.positions_mm[at * 3 + a], 1e-3) << n << " " << k;
    }
    ++frames;
  }
  EXPECT_EQ(frames, 240);
}

TEST(CaptureSystems, IngestDumpsEveryMessageOfARealMotiveSession) {
  const auto capture = test::shared_dir() / "data/natnet/motive-2.1/traffic.pcapng";
  if (!fs::exists(capture)) GTEST_SKIP() << "needs ../shared/data/natnet/motive-2.1 (not present)";
  test::ScratchDir dir;
  const auto r = test::run_to_end(tool("ingest"), {"dump", capture.string(), "--json"}, dir / "out", dir / "err", 60s);
  ASSERT_EQ(r.rc, 0) << r.err;
  std::istringstream lines(r.out);
  int frames = 0, modeldefs = 0, last = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line);
    if (j["type"] == "frame") {
      for (const char* key : {"frame", "timestamp_s", "marker_sets", "unlabeled", "rigid_bodies", "labeled"}) ASSERT_TRUE(j.contains(key)) << key;
      const auto n = j["frame"].get<int>();
      if (frames++) {
        ASSERT_EQ(n, last + 1);
      }
      last = n;
      const auto& body = j["rigid_bodies"].at(0);
      for (const char* key : {"id", "pos", "quat", "error", "valid"}) ASSERT_TRUE(body.contains(key)) << key;
      const auto& m = j["labeled"].at(0);
      for (const char* key : {"model_id", "marker_id", "pos", "size", "occluded", "pc_solved", "model_solved"}) ASSERT_TRUE(m.contains(key)) << key;
      EXPECT_LT(std::abs(m["pos"][1].get<double>()), 3.0);  // metres, as Motive sent them
    }
    if (j["type"] == "modeldef") {
      ++modeldefs;
      EXPECT_EQ(j["marker_sets"][0]["name"], "RaceQuad");
      EXPECT_EQ(j["marker_sets"][0]["markers"][4], "Marker5");
      EXPECT_EQ(j["rigid_bodies"][0]["id"], 2);
      EXPECT_EQ(j["rigid_bodies"][0]["name"], "RaceQuad");
      EXPECT_EQ(j["rigid_bodies"][0]["parent"], -1);
    }
  }
  EXPECT_EQ(frames, 518);
  EXPECT_EQ(modeldefs, 1);
  EXPECT_NE(r.err.find("550 UDP datagrams: 550 NatNet messages decoded, 0 not NatNet"), std::string::npos) << r.err;
  const auto text = test::run_to_end(tool("ingest"), {"dump", capture.string()}, dir / "out2", dir / "err2", 60s);
  EXPECT_EQ(text.rc, 0);
  EXPECT_NE(text.out.find("FRAMEOFDATA frame 162734"), std::string::npos);
  const auto bad = test::run_to_end(tool("ingest"), {"dump", demo_capture()}, dir / "out3", dir / "err3", 60s);
  EXPECT_EQ(bad.rc, 3);
  EXPECT_NE(bad.err.find("not a pcap or pcapng file"), std::string::npos) << bad.err;
}

// No capture system answers: usolver-live keeps trying, and its Status says so to usolver-listen.
TEST(CaptureSystems, ASilentCaptureSystemShowsInStatusAndListen) {
  test::ScratchDir dir;
  const auto port = free_port();
  const std::string url = "natnet://127.0.0.1:" + port + "?data_port=0";
  const std::string out = "ipc://" + (dir / "out.ipc");
  test::Process live(tool("live"), {"--in", url, "--out", out}, dir / "live.out", dir / "live.err");
  const auto listen = test::run_to_end(tool("listen"), {"--from", out, "--json", "--duration", "3"}, dir / "l.out", dir / "l.err", 20s);
  live.signal(SIGINT);
  EXPECT_EQ(live.wait(10s), 0) << live.err();
  ASSERT_EQ(listen.rc, 0) << listen.err;
  const auto j = nlohmann::json::parse(listen.out);
  ASSERT_EQ(j["silent_sources"].size(), 1u) << j.dump();
  EXPECT_EQ(j["silent_sources"][0].get<std::string>(), url + " (connecting)");
}

// --labels: a capture whose names are not the model's, mapped back. Live renames the subject (and
// its markers) before solving; solve renames the take's markers, so both solve what they would
// have solved with the model's own names.
TEST(CaptureSystems, LabelMapsRenameSubjectsAndMarkersForLiveAndSolve) {
  test::ScratchDir dir;
  auto take = read_c3d(demo_capture());
  nlohmann::json markers = nlohmann::json::object();
  for (auto& l : take.labels) {
    const auto bare = l.substr(l.rfind(':') + 1);
    markers["Stage_" + bare] = bare;
    l = "Stage_" + bare;  // what a stage's own naming might be
  }
  write_c3d(dir / "renamed.c3d", take);
  std::ofstream(dir / "map.json") << nlohmann::json{{"subjects", {{"renamed", "stage-actor"}}}, {"markers", markers}}.dump();
  const auto plain = test::run_to_end(tool("solve"), {demo_capture(), "-o", dir / "plain.csv", "--solver", "usolver-stream"}, dir / "s1.out", dir / "s1.err", 120s);
  ASSERT_EQ(plain.rc, 0) << plain.err;
  const auto mapped = test::run_to_end(tool("solve"), {dir / "renamed.c3d", "-o", dir / "mapped.csv", "--solver", "usolver-stream", "--labels", dir / "map.json"},
                                       dir / "s2.out", dir / "s2.err", 120s);
  ASSERT_EQ(mapped.rc, 0) << mapped.err;
  EXPECT_EQ(mapped.err.find("no marker"), std::string::npos) << mapped.err;
  std::ifstream a(dir / "plain.csv"), b(dir / "mapped.csv");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}), std::string(std::istreambuf_iterator<char>(b), {}));

  const auto port = free_port();
  const std::string out = "ipc://" + (dir / "out.ipc");
  test::Process live(tool("live"), {"--in", "qtm://127.0.0.1:" + port, "--out", out, "--labels", dir / "map.json", "--json"},
                     dir / "live.out", dir / "live.err");
  test::Process listen(tool("listen"), {"--from", out, "--json", "--idle", "2", "--duration", "30"}, dir / "l.out", dir / "l.err");
  std::this_thread::sleep_for(1s);  // listen subscribed before the first pose
  const auto replay = test::run_to_end(tool("replay"), {dir / "renamed.c3d", "--serve", "qtm", "--port", port, "--start", "40", "--end", "279", "--wait", "20"},
                                       dir / "r.out", dir / "r.err", 60s);
  EXPECT_EQ(replay.rc, 0) << replay.err;
  EXPECT_EQ(listen.wait(30s), 0) << listen.err();
  live.signal(SIGINT);
  EXPECT_EQ(live.wait(10s), 0) << live.err();
  const auto l = nlohmann::json::parse(listen.out(), nullptr, false);
  ASSERT_TRUE(l.is_object()) << listen.out();
  EXPECT_EQ(l["subjects"], nlohmann::json::array({"stage-actor"})) << l.dump();
  EXPECT_EQ(l["frames"].get<int>(), 240) << l.dump();
  EXPECT_EQ(live.err().find("label map:"), std::string::npos) << live.err();  // every served name was in the map
  const auto j = nlohmann::json::parse(live.out(), nullptr, false);
  ASSERT_TRUE(j.is_object()) << live.out();
  EXPECT_EQ(j["poses_out"].get<int>(), 240);
  EXPECT_EQ(j["unknown_labels"].get<int>(), 240);  // RBAC-1, which the model has no slot for, as without a map
}
