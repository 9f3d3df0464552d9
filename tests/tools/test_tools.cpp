// End-to-end tests of the real executables over loopback, on real captures.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "png_image.hpp"
#include "process.hpp"
#include "test_paths.hpp"
#include "usolver/fit/actor.hpp"
#include "usolver/fit/proportions.hpp"
#include "usolver/network/shipped_models.hpp"
#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/bvh.hpp"
#include "usolver/motion/skeleton.hpp"
#include "usolver/motion/world_frame.hpp"
#include "usolver/motion/motion_library.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/skeleton_file.hpp"
#include "usolver/motion/skeleton_profile.hpp"
#include "usolver/replay/c3d_marker_frame.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/replay/c3d_writer.hpp"
#include "usolver/replay/recording.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/core/marker_label.hpp"
#include "usolver/core/subject_shard.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/wire/message_kind.hpp"
#include "usolver/transport/publisher.hpp"

using namespace usolver;
using usolver::motion::default_marker_layout_path;
using usolver::motion::load_marker_layout;
using usolver::motion::MarkerLayout;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

std::string tool(const std::string& verb) { return (test::bin_dir() / ("usolver-" + verb)).string(); }
std::string demo_capture() { return (test::source_dir() / "replay/data/cmu_01_01.c3d").string(); }

using test::Run;

Run run(const test::ScratchDir& dir, const std::string& verb, std::vector<std::string> args,
        std::chrono::milliseconds timeout = 60s) {
  return test::run_to_end(tool(verb), std::move(args), dir / (verb + ".out"), dir / (verb + ".err"), timeout);
}

// What usolver-live --json printed, listen's JSON summary and live's log.
struct LiveRun {
  nlohmann::json live, listen;
  std::string log;
};

// usolver-live --json with `live_args`, fed frames 40-279 of the demo capture by usolver-replay at
// its 120 Hz, listened to by usolver-listen; live is stopped with SIGINT.
LiveRun live_on_demo_capture(const test::ScratchDir& dir, std::vector<std::string> live_args) {
  const std::string in = "ipc://" + (dir / "in.ipc"), out = "ipc://" + (dir / "out.ipc");
  live_args.insert(live_args.begin(), {"--in", in, "--out", out, "--json"});
  test::Process live(tool("live"), live_args, dir / "live.out", dir / "live.err");
  test::Process listen(tool("listen"), {"--from", out, "--json", "--idle", "3", "--duration", "60"},
                       dir / "listen.out", dir / "listen.err");
  std::this_thread::sleep_for(1s);
  const auto replay = run(dir, "replay", {demo_capture(), "--to", in, "--start", "40", "--end", "279"});
  EXPECT_EQ(replay.rc, 0) << replay.err;
  EXPECT_EQ(listen.wait(30s), 0) << listen.err();
  live.signal(SIGINT);
  EXPECT_EQ(live.wait(10s), 0) << live.err();
  return {nlohmann::json::parse(live.out()), nlohmann::json::parse(listen.out()), live.err()};
}

}  // namespace

TEST(Tools, HelpVersionAndBadUsage) {
  test::ScratchDir dir;
  for (const char* verb : {"live", "replay", "record", "listen", "data", "train", "eval", "solve", "calibrate", "report", "compare",
                           "proxy", "keygen"}) {
    SCOPED_TRACE(verb);
    const auto help = run(dir, verb, {"--help"});
    EXPECT_EQ(help.rc, 0);
    EXPECT_NE(help.out.find("Usage"), std::string::npos);
    const auto version = run(dir, verb, {"--version"});
    EXPECT_EQ(version.rc, 0);
    EXPECT_NE(version.out.find(USOLVER_VERSION), std::string::npos);
    EXPECT_EQ(run(dir, verb, {"--no-such-flag"}).rc, 2);
  }
}

TEST(Tools, ReplayLiveListenStreamsARealCaptureInOrder) {
  test::ScratchDir dir;
  const std::string in = "ipc://" + (dir / "in.ipc"), out = "ipc://" + (dir / "out.ipc");
  // The streaming backbone at 240 Hz, with the cheap classical solver so the solve cannot be what
  // limits the frame count (the network's rate is the benchmarks' business).
  test::Process live(tool("live"), {"--in", in, "--out", out, "--solver", "cluster"}, dir / "live.out", dir / "live.err");
  test::Process listen(tool("listen"), {"--from", out, "--json", "--idle", "3", "--duration", "60"},
                       dir / "listen.out", dir / "listen.err");
  std::this_thread::sleep_for(1s);  // both connected before the take starts
  // 600 frames at twice real time (240 Hz): 2.5 s.
  const auto replay = run(dir, "replay", {demo_capture(), "--to", in, "--rate", "2", "--start", "40", "--end", "639"});
  ASSERT_EQ(replay.rc, 0) << replay.err;
  ASSERT_EQ(listen.wait(30s), 0) << listen.err();
  live.signal(SIGINT);
  EXPECT_EQ(live.wait(10s), 0) << live.err();
  EXPECT_NE(live.err().find("solver: cluster"), std::string::npos);  // says plainly which solver
  EXPECT_NE(live.err().find("RBAC-1"), std::string::npos);           // unknown label reported
  const auto summary = nlohmann::json::parse(listen.out());
  const auto frames = summary["frames"].get<int>();
  // Latest wins skips frames when the solve thread is starved of CPU; counting them is checked
  // below, the rate is the benchmarks' business.
  EXPECT_GE(frames, 300);
  EXPECT_LE(frames, 600);
  EXPECT_EQ(summary["out_of_order"].get<int>(), 0);
  EXPECT_EQ(summary["rejected"].get<int>(), 0);
  EXPECT_EQ(frames + summary["dropped"].get<int>(), 600);  // every frame arrived or is counted
  EXPECT_EQ(summary["subjects"][0], "cmu_01_01");
  for (const char* key : {"pipeline_latency_ms", "end_to_end_latency_ms"})
    for (const char* q : {"p50", "p99", "p999", "max"}) EXPECT_GE(summary[key][q].get<double>(), 0.0) << key << q;
  EXPECT_GT(summary["rate_hz"].get<double>(), 130.0);  // --rate 2 ran faster than the capture's 120 Hz
}

TEST(Tools, RecordThenReplayIsMessageIdentical) {
  test::ScratchDir dir;
  const std::string a = "ipc://" + (dir / "a.ipc"), b = "ipc://" + (dir / "b.ipc");
  // Record a replayed capture...
  test::Process rec1(tool("record"), {"--from", a, "-o", dir / "first.urec", "--idle", "2"}, dir / "r1.out", dir / "r1.err");
  std::this_thread::sleep_for(500ms);
  ASSERT_EQ(run(dir, "replay", {demo_capture(), "--to", a, "--rate", "8", "--end", "339"}).rc, 0);
  ASSERT_EQ(rec1.wait(30s), 0) << rec1.err();
  // ...then replay the recording and record it again.
  test::Process rec2(tool("record"), {"--from", b, "-o", dir / "second.urec", "--idle", "2"}, dir / "r2.out", dir / "r2.err");
  std::this_thread::sleep_for(500ms);
  ASSERT_EQ(run(dir, "replay", {dir / "first.urec", "--to", b, "--rate", "8"}).rc, 0);
  ASSERT_EQ(rec2.wait(30s), 0) << rec2.err();
  RecordingReader first(dir / "first.urec"), second(dir / "second.urec");
  RecordedMessage m1, m2;
  int n = 0;
  while (first.next(m1)) {
    ASSERT_TRUE(second.next(m2)) << "second recording ends after " << n << " messages";
    EXPECT_EQ(m1.topic, m2.topic);
    ASSERT_EQ(m1.payload, m2.payload) << "message " << n;
    ++n;
  }
  EXPECT_FALSE(second.next(m2));
  EXPECT_EQ(n, 300);
  MarkerFrame f;
  ASSERT_EQ(decode({m1.payload.data(), m1.payload.size()}, f), DecodeError::none);
  EXPECT_EQ(f.frame_number, 339);  // original C3D frame numbers

  // A recording as a load test's actors (issue 29 item 4): each frame as SUBJECT-1 and SUBJECT-2.
  test::Process rec3(tool("record"), {"--from", a, "-o", dir / "two.urec", "--idle", "2"}, dir / "r3.out", dir / "r3.err");
  std::this_thread::sleep_for(500ms);
  ASSERT_EQ(run(dir, "replay", {dir / "first.urec", "--to", a, "--rate", "8", "--subjects", "2"}).rc, 0);
  ASSERT_EQ(rec3.wait(30s), 0) << rec3.err();
  RecordingReader two(dir / "two.urec");
  std::map<std::string, int> per_subject;
  while (two.next(m2)) {
    ASSERT_EQ(decode({m2.payload.data(), m2.payload.size()}, f), DecodeError::none);
    EXPECT_EQ(m2.topic, topic(MessageKind::marker_frame, f.subject));
    ++per_subject[f.subject];
  }
  EXPECT_EQ(per_subject, (std::map<std::string, int>{{"cmu_01_01-1", 300}, {"cmu_01_01-2", 300}}));
}

TEST(Tools, BadInputFilesGetExitCode3AndTheirName) {
  test::ScratchDir dir;
  std::vector<std::string> files = {dir / "absent.c3d"};
  std::ofstream(dir / "junk.c3d") << std::string(2000, 'j');
  files.push_back(dir / "junk.c3d");
  if (fs::exists(test::shared_dir() / "data")) {
    files.push_back((test::shared_dir() / "data/c3d/btk/Input/C3DSamples/others/Empty.c3d").string());
    files.push_back((test::shared_dir() / "data/c3d/ezc3d/Optotrak.c3d").string());
  }
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const auto r = run(dir, "replay", {f, "--to", "ipc://" + (dir / "x.ipc"), "--wait", "0"});
    EXPECT_EQ(r.rc, 3);
    EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
  }
  std::ofstream(dir / "bad.json") << "{";
  EXPECT_EQ(run(dir, "live", {"--solver", "cluster", "--profile", dir / "bad.json"}).rc, 3);
  EXPECT_EQ(run(dir, "live", {"--model", dir / "bad.json"}).rc, 3);
  EXPECT_EQ(run(dir, "live", {"--model", dir / "none.pt"}).rc, 3);
}

TEST(Tools, BindFailureGetsExitCode4) {
  test::ScratchDir dir;
  const std::string ep = "ipc://" + (dir / "busy.ipc");
  test::Process first(tool("live"), {"--in", "ipc://" + (dir / "i.ipc"), "--out", ep}, dir / "1.out", dir / "1.err");
  std::this_thread::sleep_for(500ms);
  const auto second = run(dir, "live", {"--in", "ipc://" + (dir / "i.ipc"), "--out", "tcp://999.0.0.1:1"});
  EXPECT_EQ(second.rc, 4) << second.err;
  EXPECT_NE(second.err.find("tcp://999.0.0.1:1"), std::string::npos);
  first.signal(SIGTERM);
  EXPECT_EQ(first.wait(10s), 0);
}

// usolver-data synth: a take's synthetic markers as a standard C3D that the reader takes back and
// the live pipeline streams like any capture.
TEST(Tools, DataSynthWritesAC3dThatReplaysThroughLive) {
  USOLVER_REQUIRE_SHARED();
  test::ScratchDir dir;
  const auto motion = test::shared_dir() / "data/motion/cmu/16";
  const std::string c3d = dir / "synth.c3d";
  const auto synth = run(dir, "data", {"synth", "--asf", motion / "16.asf", "--amc", motion / "16_15.amc", "-o", c3d,
                                       "--noise", "0.1,0.1,0.3", "--seed", "4", "--randomize"});
  ASSERT_EQ(synth.rc, 0) << synth.err;
  const C3dTake take = read_c3d(c3d);
  EXPECT_EQ(take.point_count, 41);
  EXPECT_EQ(take.labels.front(), "LFHD");
  EXPECT_EQ(take.frame_count, 471);
  EXPECT_EQ(take.first_frame, 1);  // C3D frame k = AMC frame k
  EXPECT_EQ(take.rate_hz, 120);
  std::size_t occluded = 0;
  for (auto v : take.valid) occluded += v == 0;
  EXPECT_GT(occluded, 0u);
  EXPECT_LT(occluded, take.valid.size() / 4);
  EXPECT_EQ(run(dir, "data", {"synth", "--asf", motion / "16.asf", "--amc", motion / "16_15.amc", "-o", c3d, "--noise", "0.1,x"}).rc, 2);

  const std::string in = "ipc://" + (dir / "in.ipc"), out = "ipc://" + (dir / "out.ipc");
  test::Process live(tool("live"), {"--in", in, "--out", out, "--solver", "cluster", "--json"}, dir / "live.out", dir / "live.err");
  test::Process listen(tool("listen"), {"--from", out, "--json", "--idle", "3", "--duration", "60"}, dir / "listen.out",
                       dir / "listen.err");
  std::this_thread::sleep_for(1s);
  const auto replay = run(dir, "replay", {c3d, "--to", in, "--rate", "2"});
  ASSERT_EQ(replay.rc, 0) << replay.err;
  ASSERT_EQ(listen.wait(30s), 0) << listen.err();
  live.signal(SIGINT);
  EXPECT_EQ(live.wait(10s), 0) << live.err();
  // Every frame reached live and was solved or skipped by latest wins (which a busy machine may
  // do to any frame, the first and last included, so the receiver's gaps do not count them all);
  // every pose live published reached the receiver. A real loss breaks one of the three.
  const auto served = nlohmann::json::parse(live.out());
  EXPECT_EQ(served["frames_in"].get<int>(), 471) << live.out();
  EXPECT_EQ(served["poses_out"].get<int>() + served["skipped"].get<int>(), 471) << live.out();
  const auto summary = nlohmann::json::parse(listen.out());
  EXPECT_EQ(summary["frames"].get<int>(), served["poses_out"].get<int>()) << listen.out();
  EXPECT_GE(summary["frames"].get<int>(), 235);  // the cluster solver keeps up with most of 240 Hz
  EXPECT_EQ(summary["subjects"][0], "synth");
}

TEST(Tools, DataSummaryCalibrateAndCrosscheckReportTheirFigures) {
  USOLVER_REQUIRE_SHARED();
  test::ScratchDir dir;
  const auto summary = run(dir, "data", {"summary"});
  ASSERT_EQ(summary.rc, 0) << summary.err;
  EXPECT_NE(summary.out.find("| test | 13 14 hdm05-mm |"), std::string::npos) << summary.out;
  const auto real = test::shared_dir() / "data/real/cmu-01_01";
  const auto cal = run(dir, "data", {"calibrate", "--c3d", real / "01_01.c3d", "--asf", real / "01.asf", "--amc",
                                     real / "01_01.amc", "--amc-frame-1-is-c3d-frame", "40", "-o", dir / "layout.json"});
  ASSERT_EQ(cal.rc, 0) << cal.err;
  EXPECT_NE(cal.out.find("mean per-marker RMS residual"), std::string::npos);
  EXPECT_NE(cal.out.find("FK root vs waist-marker centroid (2751 frames)"), std::string::npos);
  // The shipped calibration of this take is exactly what this command writes, and the shipped
  // layout model exactly what layout-stats fits to the shipped calibrations.
  EXPECT_EQ(load_marker_layout(dir / "layout.json").markers.size(), 41u);
  const auto profiles = test::source_dir() / "solver/profiles";
  const auto same_offsets = [](const MarkerLayout& a, const MarkerLayout& b, bool sigma) {
    ASSERT_EQ(a.markers.size(), b.markers.size());
    for (std::size_t i = 0; i < a.markers.size(); ++i) {
      EXPECT_LT((a.markers[i].offset_mm - b.markers[i].offset_mm).norm(), 0.01) << a.markers[i].name;
      if (sigma) {
        EXPECT_LT((a.markers[i].sigma_mm - b.markers[i].sigma_mm).norm(), 0.01) << a.markers[i].name;
      }
    }
  };
  same_offsets(load_marker_layout(profiles / "calibrations/cmu-01_01.json"), load_marker_layout(dir / "layout.json"), false);
  const auto stats = run(dir, "data", {"layout-stats", "--calibration", profiles / "calibrations/cmu-01_01.json", "--calibration",
                                       profiles / "calibrations/cmu-05_13.json", "--population", profiles / "cmu41_population.json",
                                       "-o", dir / "model.json"});
  ASSERT_EQ(stats.rc, 0) << stats.err;
  EXPECT_NE(stats.out.find("| LTHI | lfemur | - |"), std::string::npos) << stats.out;
  EXPECT_NE(stats.out.find("mean distance between the same marker of two drawn actors"), std::string::npos) << stats.out;
  same_offsets(load_marker_layout(default_marker_layout_path()), load_marker_layout(dir / "model.json"), true);
  const auto motion = test::shared_dir() / "data/motion";
  const auto cc = run(dir, "data", {"crosscheck", "--asf", motion / "cmu/131/131.asf", "--amc", motion / "cmu/131/131_01.amc",
                                    "--bvh", motion / "bvh/131_01.bvh"});
  ASSERT_EQ(cc.rc, 0) << cc.err;
  EXPECT_NE(cc.out.find("| ltibia | yes |"), std::string::npos) << cc.out;
  EXPECT_EQ(run(dir, "data", {"calibrate", "--c3d", dir / "layout.json", "--asf", real / "01.asf", "--amc", real / "01_01.amc"}).rc, 3);
}

// usolver-live runs the shipped U-Solver model by default, on a real capture at its real rate.
// By default usolver-live runs the shipped streaming model and solves every frame of the real
// capture (no latest-wins skipping); its own --json summary says so in numbers, and on real Vicon
// markers the live solve stays near the Vicon solve (model card of usolver-cmu41-stream).
TEST(Tools, LiveSolvesEveryFrameOfARealCaptureByDefault) {
  test::ScratchDir dir;
  const auto r = live_on_demo_capture(dir, {});
  EXPECT_NE(r.log.find("solver: usolver"), std::string::npos) << r.log;
  EXPECT_NE(r.live["model"].get<std::string>().find("usolver-cmu41-stream"), std::string::npos) << r.live.dump();
  EXPECT_EQ(r.live["frames_in"].get<int>(), 240) << r.live.dump();
  EXPECT_EQ(r.live["poses_out"].get<int>(), 240) << r.live.dump();
  for (const char* key : {"skipped", "dropped", "rejected", "duplicates", "source_restarts", "solve_failures"})
    EXPECT_EQ(r.live[key].get<int>(), 0) << key;
  for (const char* q : {"p50", "p99", "p999", "max"}) EXPECT_GT(r.live["latency_ms"][q].get<double>(), 0.0) << q;
  EXPECT_LE(r.live["latency_ms"]["p50"].get<double>(), r.live["latency_ms"]["max"].get<double>());
  EXPECT_GT(r.live["resident_memory_kb"].get<int>(), 10'000);
  EXPECT_GE(r.live["peak_resident_memory_kb"].get<int>(), r.live["resident_memory_kb"].get<int>());
  EXPECT_EQ(r.live.value("failed", true), false);
  EXPECT_EQ(r.listen["frames"].get<int>(), 240) << r.listen.dump();
  EXPECT_EQ(r.listen["out_of_order"].get<int>(), 0);
  EXPECT_EQ(r.log.find("not keeping up"), std::string::npos) << r.log;

  const auto real = test::shared_dir() / "data/real/cmu-01_01";
  if (!fs::exists(real)) GTEST_SKIP() << "needs ../shared/data/real/cmu-01_01 (not present) for the accuracy check";
  // usolver-report --live defaults to the same streaming model.
  const auto report = run(dir, "report", {real / "01_01.c3d", "-o", dir / "report.html", "--live", "--asf", real / "01.asf",
                                          "--amc", real / "01_01.amc", "--truth-start", "40"});
  ASSERT_EQ(report.rc, 0) << report.err;
  EXPECT_NE(report.err.find("usolver-cmu41-stream"), std::string::npos) << report.err;
  const auto at = report.err.find("MPJPE ");
  ASSERT_NE(at, std::string::npos) << report.err;
  EXPECT_LT(std::stod(report.err.substr(at + 6)), 40.0) << report.err;  // model card: 27.5 mm
}

// A window model whose whole-window solve takes longer than a frame period cannot keep up on these
// cores: latest wins skips frames, and usolver-live says so while it happens, with the fix.
TEST(Tools, LiveSaysWhenTheSolverCannotKeepUp) {
  const std::string model = (test::source_dir() / "solver/models/usolver-cmu41.safetensors").string();
  test::ScratchDir dir;
  const auto r = live_on_demo_capture(dir, {"--model", model});
  const auto skipped = r.live["skipped"].get<int>();
  EXPECT_EQ(r.live["frames_in"].get<int>(), 240) << r.live.dump();
  EXPECT_EQ(r.live["poses_out"].get<int>() + skipped + r.live["solve_failures"].get<int>(), 240) << r.live.dump();
  EXPECT_EQ(r.listen["frames"].get<int>(), r.live["poses_out"].get<int>());
  if (skipped == 0) GTEST_SKIP() << "this machine solved every window in time; nothing to warn about";
  EXPECT_NE(r.log.find("not keeping up"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("usolver-cmu41-stream"), std::string::npos) << "the warning names the fix: " << r.log;
}

// Issue 21's first finding, end to end: a source sends subject 'evil' frame -100, then frame
// INT64_MAX (well-formed MarkerFrames). That used to spin usolver-live's solve thread: no subject
// got another pose and SIGTERM did not end it. Now another subject keeps every pose, the jump is
// one source restart, and SIGTERM ends usolver-live within a second.
TEST(Tools, WildFrameNumbersStopNoSubjectAndSigtermStillEndsLive) {
  test::ScratchDir dir;
  const std::string in = "ipc://" + (dir / "in.ipc"), out = "ipc://" + (dir / "out.ipc");
  zmq::context_t context(1);
  Publisher source(context, in);  // usolver-live connects to its --in
  test::Process live(tool("live"), {"--in", in, "--out", out, "--json"}, dir / "live.out", dir / "live.err");
  test::Process listen(tool("listen"), {"--from", out, "--json", "--idle", "3", "--duration", "60"},
                       dir / "listen.out", dir / "listen.err");
  for (int i = 0; i < 200 && source.take_new_subscriptions() == 0; ++i) std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(1s);  // listen connected too
  const auto take = read_c3d(demo_capture());
  Encoder encoder;
  MarkerFrame frame;
  frame.frame_rate_hz = 240.f;
  fill_marker_frame(take, 100, frame);
  frame.subject = "evil";
  for (const std::int64_t n : {std::int64_t{-100}, std::numeric_limits<std::int64_t>::max()}) {
    frame.frame_number = n;
    ASSERT_TRUE(source.send(topic(MessageKind::marker_frame, frame.subject), encoder.encode(frame)));
  }
  constexpr int frames = 300;
  for (int i = 0; i < frames; ++i) {
    fill_marker_frame(take, 40 + i, frame);
    frame.subject = "actor";
    frame.capture_time_ns = wall_clock_ns();
    ASSERT_TRUE(source.send(topic(MessageKind::marker_frame, frame.subject), encoder.encode(frame)));
    std::this_thread::sleep_for(4ms);
  }
  ASSERT_EQ(listen.wait(30s), 0) << listen.err();
  const auto t0 = std::chrono::steady_clock::now();
  live.signal(SIGTERM);
  EXPECT_EQ(live.wait(5s), 0) << live.err();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s) << "SIGTERM ends usolver-live within a second";
  const auto summary = nlohmann::json::parse(live.out());
  EXPECT_EQ(summary["frames_in"].get<int>(), frames + 2) << summary.dump();
  EXPECT_EQ(summary["poses_out"].get<int>(), frames + 2) << "every frame of both subjects solved: " << summary.dump();
  EXPECT_EQ(summary["source_restarts"].get<int>(), 1) << summary.dump();
  EXPECT_EQ(summary["dropped"].get<int>(), 0) << "a jump is not 10^18 dropped frames: " << summary.dump();
  const auto heard = nlohmann::json::parse(listen.out());
  EXPECT_EQ(heard["frames"].get<int>(), frames + 2) << heard.dump();
  EXPECT_EQ(heard["subjects"], (nlohmann::json{"actor", "evil"}));
}

// A receiver asks for the Unreal profile and gets it: listen's summary and the engine-style
// example both see cm, Z up, left-handed poses of the real capture, with the pelvis ~1 m up.
TEST(Tools, LiveServesTheUnrealProfileToTheExampleReceiver) {
  test::ScratchDir dir;
  const std::string in = "ipc://" + (dir / "in.ipc"), out = "ipc://" + (dir / "out.ipc");
  test::Process live(tool("live"), {"--in", in, "--out", out, "--solver", "cluster", "--output-profile", "unreal"},
                     dir / "live.out", dir / "live.err");
  test::Process listen(tool("listen"), {"--from", out, "--json", "--idle", "3", "--duration", "60"},
                       dir / "listen.out", dir / "listen.err");
  test::Process example((test::bin_dir() / "usolver-example-receiver").string(), {out, "6"}, dir / "example.out",
                        dir / "example.err");
  std::this_thread::sleep_for(1s);
  const auto replay = run(dir, "replay", {demo_capture(), "--to", in, "--start", "40", "--end", "519"});
  ASSERT_EQ(replay.rc, 0) << replay.err;
  ASSERT_EQ(listen.wait(30s), 0) << listen.err();
  ASSERT_EQ(example.wait(30s), 0) << example.err();
  live.signal(SIGINT);
  EXPECT_EQ(live.wait(10s), 0) << live.err();
  const auto summary = nlohmann::json::parse(listen.out());
  const auto& skeleton = summary["skeletons"]["cmu_01_01"];
  EXPECT_EQ(skeleton["profile"], "unreal");
  EXPECT_EQ(skeleton["length_unit"], "cm");
  EXPECT_EQ(skeleton["handedness"], "left");
  EXPECT_EQ(summary["poses_without_skeleton"].get<int>(), 0);
  const auto text = example.out();
  const auto at = text.rfind("cmu_01_01 frame ");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_NE(text.find("(unreal, Z up, left-handed)", at), std::string::npos) << text;
  float x = 0, y = 0, z = 0;
  ASSERT_EQ(std::sscanf(text.c_str() + text.find("root at", at), "root at %f %f %f cm", &x, &y, &z), 3) << text;
  EXPECT_GT(z, 60.f);  // the root (pelvis) of a standing, walking subject, in cm
  EXPECT_LT(z, 130.f);
}

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else out.back() += c;
  }
  return out;
}

}  // namespace

// usolver-solve's CSV of the demo capture: the contract (header, one row per frame and joint, C3D
// frame numbers, ASF names, unit quaternions); returns the solved root's mean distance (mm) from
// the capture's waist markers, which shows positions in mm in the C3D frame.
double check_solved_csv(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "frame,joint,x,y,z,qw,qx,qy,qz");
  const C3dTake take = read_c3d(demo_capture());
  const auto joints = usolver::motion::load_skeleton_profile(usolver::motion::default_skeleton_profile_path()).joints;
  int lfwt = -1, rbwt = -1;
  for (int i = 0; i < take.point_count; ++i) {
    if (take.labels[i] == "LFWT") lfwt = i;
    if (take.labels[i] == "RBWT") rbwt = i;
  }
  std::size_t rows = 0;
  double root_to_waist = 0;
  int waist_frames = 0;
  while (std::getline(in, line)) {
    const auto f = split_csv(line);
    if (f.size() != 9u) return ADD_FAILURE() << line, 1e9;
    const std::int64_t frame = std::stoll(f[0]);
    if (frame != take.first_frame + static_cast<std::int64_t>(rows / joints.size()) || f[1] != joints[rows % joints.size()])
      return ADD_FAILURE() << "row " << rows << ": " << line, 1e9;
    double norm = 0;
    for (int k = 5; k < 9; ++k) norm += std::stod(f[k]) * std::stod(f[k]);
    EXPECT_NEAR(norm, 1.0, 2e-4) << line;
    const auto t = frame - take.first_frame;
    if (f[1] == "root" && take.is_valid(t, lfwt) && take.is_valid(t, rbwt)) {
      const float* a = take.position(t, lfwt);
      const float* b = take.position(t, rbwt);
      root_to_waist += std::hypot(std::stod(f[2]) - (a[0] + b[0]) / 2, std::stod(f[3]) - (a[1] + b[1]) / 2, std::stod(f[4]) - (a[2] + b[2]) / 2);
      ++waist_frames;
    }
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<std::size_t>(take.frame_count) * joints.size());
  EXPECT_GT(waist_frames, 1000);
  return root_to_waist / std::max(waist_frames, 1);
}

// usolver-solve on a real capture: the CSV contract and a BVH that reads back.
TEST(Tools, SolveWritesCsvAndBvhOfARealCapture) {
  test::ScratchDir dir;
  const auto csv = run(dir, "solve", {demo_capture(), "-o", dir / "take.csv"}, 180s);
  ASSERT_EQ(csv.rc, 0) << csv.err;
  EXPECT_LT(check_solved_csv(dir / "take.csv"), 500.0);  // the solved pelvis is where the capture's waist is
  // Issue 28 item 5: the default calibrates the take (guided) and refines each frame onto that actor.
  EXPECT_NE(csv.err.find("calibrated the actor on"), std::string::npos) << csv.err;
  EXPECT_NE(csv.err.find("guide the calibration"), std::string::npos) << csv.err;
  EXPECT_NE(csv.err.find("each frame refined onto the actor's markers"), std::string::npos) << csv.err;
  const auto plain = run(dir, "solve", {demo_capture(), "-o", dir / "plain.csv", "--no-calibrate"}, 120s);
  ASSERT_EQ(plain.rc, 0) << plain.err;
  EXPECT_EQ(plain.err.find("calibrated the actor"), std::string::npos) << plain.err;
  EXPECT_EQ(plain.err.find("refined"), std::string::npos) << plain.err;
  const C3dTake take = read_c3d(demo_capture());
  const auto joints = usolver::motion::load_skeleton_profile(usolver::motion::default_skeleton_profile_path()).joints;

  const auto bvh = run(dir, "solve", {demo_capture(), "-o", dir / "take.bvh"}, 180s);
  ASSERT_EQ(bvh.rc, 0) << bvh.err;
  const auto read = usolver::motion::read_bvh(dir / "take.bvh", usolver::motion::WorldFrame{});
  EXPECT_EQ(read.skeleton.names, joints);
  EXPECT_EQ(read.motion.frame_count(), take.frame_count);
  EXPECT_NEAR(read.motion.rate_hz, 120.0, 0.01);
  // Issue 28 item 4: the BVH's rotations on its skeleton are the CSV's pose (a network's free
  // joints once differed from them by 20.5 mm on average, up to 151 mm).
  const auto in_mm = usolver::motion::read_bvh(dir / "take.bvh", {usolver::motion::asf_to_c3d(1.0).A, 10.0});
  std::ifstream rows(dir / "take.csv");
  std::string line;
  std::getline(rows, line);
  usolver::motion::GlobalPose pose;
  double sum = 0, worst = 0;
  std::size_t n = 0;
  for (int t = 0; t < in_mm.motion.frame_count(); ++t) {
    usolver::motion::forward_kinematics(in_mm.skeleton, in_mm.motion.root_mm[t], &in_mm.motion.local[static_cast<std::size_t>(t) * joints.size()], pose);
    for (std::size_t j = 0; j < joints.size() && std::getline(rows, line); ++j) {
      std::stringstream fields(line);
      std::string cell;
      std::vector<std::string> c;
      while (std::getline(fields, cell, ',')) c.push_back(cell);
      ASSERT_EQ(c.size(), 9u);
      const double miss = (pose.p_WJ[j] - usolver::motion::Vec3(std::stod(c[2]), std::stod(c[3]), std::stod(c[4]))).norm();
      sum += miss, worst = std::max(worst, miss), ++n;
    }
  }
  ASSERT_EQ(n, static_cast<std::size_t>(take.frame_count) * joints.size());
  EXPECT_LT(sum / n, 0.5);
  EXPECT_LT(worst, 2.0);
  EXPECT_EQ(run(dir, "solve", {demo_capture(), "-o", dir / "take.txt"}).rc, 3);
  EXPECT_EQ(run(dir, "solve", {dir / "take.csv", "-o", dir / "x.csv"}).rc, 3);
}

// usolver-calibrate on a real capture writes an actor that usolver-solve's ik solves with; --calibrate
// does both in one; a network solves on its bones; a broken actor file is bad input, named.
// Issue 28 item 1: the actor a take's Vicon solve implies, the reference usolver-calibrate is
// scored against. It reproduces the solve: the solve's joints carry the oracle's markers onto the
// capture's to the solve's own residual, and its bones are the ASF's.
TEST(Tools, OracleActorReproducesTheViconSolve) {
  USOLVER_REQUIRE_SHARED();
  test::ScratchDir dir;
  const auto real = test::shared_dir() / "data/real/cmu-01_01";
  const auto made = run(dir, "data", {"oracle-actor", "--c3d", real / "01_01.c3d", "--asf", real / "01.asf", "--amc", real / "01_01.amc",
                                      "--amc-frame-1-is-c3d-frame", "40", "-o", dir / "oracle.json"});
  ASSERT_EQ(made.rc, 0) << made.err;
  const usolver::fit::Actor oracle = usolver::fit::load_actor(dir / "oracle.json");
  EXPECT_EQ(oracle.markers.size(), 41u);
  EXPECT_LT(oracle.rms_mm, 25.0);  // the Vicon solve's own marker residual on this take: 16.9 mm

  using namespace usolver::motion;
  const Take solve = read_amc(read_asf(real / "01.asf"), real / "01_01.amc");
  SkeletonProfile profile = load_skeleton_profile(default_skeleton_profile_path());
  profile.bind(solve.skeleton);
  const ProfileTake take = to_profile_take(solve, profile);
  ASSERT_EQ(oracle.joints, profile.joints);
  for (std::size_t j = 0; j < take.offsets_mm.size(); ++j)
    EXPECT_LT((oracle.body.bone_mm[j] - take.offsets_mm[j]).norm(), 0.01) << profile.joints[j];
  const usolver::C3dTake c3d = usolver::read_c3d(real / "01_01.c3d");
  std::vector<int> column;  // the capture's point of each oracle marker
  for (const auto& name : oracle.markers) {
    int found = -1;
    for (int p = 0; p < c3d.point_count; ++p)
      if (usolver::canonical_marker_label(c3d.labels[p]) == usolver::canonical_marker_label(name)) found = p;
    column.push_back(found);
  }
  double sum = 0;
  int n = 0;
  std::vector<Mat3> R;
  std::vector<Vec3> p;
  const int shift = 40 + solve.motion.first_frame - 1 - static_cast<int>(c3d.first_frame);  // AMC frame 1 = C3D frame 40
  for (int f = 0; f < take.frame_count(); f += 25) {
    profile_pose(take, f, nullptr, 1.0, R, p);
    for (std::size_t m = 0; m < oracle.markers.size(); ++m) {
      const int k = f + shift;
      if (column[m] < 0 || k < 0 || k >= c3d.frame_count || !c3d.valid[static_cast<std::size_t>(k * c3d.point_count + column[m])]) continue;
      const int j = oracle.body.marker_joint[m];
      const float* x = c3d.position(k, column[m]);
      sum += (p[j] + R[j] * oracle.body.marker_mm[m] - Vec3(x[0], x[1], x[2])).norm();
      ++n;
    }
  }
  ASSERT_GT(n, 1000);
  EXPECT_LT(sum / n, 25.0) << "the oracle's markers on the solve's joints miss the capture's by " << sum / n << " mm on average";
}

// Issue 28 item 1: the calibration's scoreboard. With the oracle actor, ik lands near the Vicon
// solve's own residual (the issue measured 13.9, 25.4 and 9.6 mm); the table says how far
// usolver-calibrate's actor is from it.
TEST(Tools, EvalActorErrorScoresTheCalibrationAgainstTheOracle) {
  USOLVER_REQUIRE_SHARED();
  test::ScratchDir dir;
  const auto eval = run(dir, "eval", {"--solver", "ik", "--actor-error", "--json", dir / "actor_error.json"}, 300s);
  ASSERT_EQ(eval.rc, 0) << eval.err;
  EXPECT_NE(eval.out.find("| take | joints mean mm | markers mean mm |"), std::string::npos) << eval.out;
  std::ifstream in(dir / "actor_error.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["actor_error"].size(), 3u);
  for (const auto& r : j["actor_error"]) {
    EXPECT_EQ(r["joint_mm"].size(), j["joints"].size());
    EXPECT_EQ(r["marker_mm"].size(), j["markers"].size());
    EXPECT_GT(r["mean_joint_mm"].get<double>(), 0.0);
    EXPECT_LT(r["ik_oracle_mpjpe_mm"].get<double>(), r["ik_template_mpjpe_mm"].get<double>()) << r["take"];
    // Every take moves its hips enough for a sphere fit; each centre is scored against the solve.
    std::vector<std::string> placed;
    for (const auto& f : r["functional_joints"]) {
      placed.push_back(f["joint"]);
      EXPECT_GE(f["pinned_axes"].get<int>(), 2);
      EXPECT_GT(f["mean_mm"].get<double>(), 0.0);
    }
    EXPECT_NE(std::find(placed.begin(), placed.end(), "lfemur"), placed.end()) << r["take"];
    EXPECT_NE(std::find(placed.begin(), placed.end(), "rfemur"), placed.end()) << r["take"];
  }
  // Guided by the streaming model's joints (usolver-calibrate's default) on the bones the
  // skeletons' proportions predict without the take's subject: cmu-01_01's actor lands within 20 mm
  // of the oracle (17.8; 44.0 from the markers alone). On the template's bones, which are subject
  // 01's own, it lands within 12 (10.3), but on the two other actors the proportions' bones land
  // nearer (32.5 vs 40.6, 20.9 vs 25.0 mm). ik with the guided actor beats ik with the markers-only
  // one on the two takes the guide helps most (19.2 vs 43.0, 45.4 vs 54.1 mm).
  EXPECT_LT(j["actor_error"][0]["mean_joint_mm"].get<double>(), 20.0);
  EXPECT_LT(j["actor_error"][0]["template_bones_mean_joint_mm"].get<double>(), 12.0);
  for (int take : {1, 2})
    EXPECT_LT(j["actor_error"][take]["mean_joint_mm"].get<double>(), j["actor_error"][take]["template_bones_mean_joint_mm"].get<double>())
        << j["actor_error"][take]["take"];
  EXPECT_GT(j["actor_error"][0]["markers_only_mean_joint_mm"].get<double>(), 30.0);
  for (int take : {0, 1})
    EXPECT_LT(j["actor_error"][take]["ik_calibrated_mpjpe_mm"].get<double>(), j["actor_error"][take]["ik_markers_only_mpjpe_mm"].get<double>())
        << j["actor_error"][take]["take"];
  EXPECT_NEAR(j["actor_error"][0]["ik_oracle_mpjpe_mm"].get<double>(), 13.9, 1.5);  // cmu-01_01
  EXPECT_NEAR(j["actor_error"][1]["ik_oracle_mpjpe_mm"].get<double>(), 25.4, 2.5);  // cmu-05_13
  EXPECT_NEAR(j["actor_error"][2]["ik_oracle_mpjpe_mm"].get<double>(), 9.6, 1.5);   // cmu-02_01
}

// The shipped skeletons the calibration's proportions learn from are every ASF of ../shared,
// remade by usolver-data skeletons to the same bones; its leave-one-out table beats the template.
TEST(Tools, DataSkeletonsRemakesTheShippedSkeletons) {
  USOLVER_REQUIRE_SHARED();
  test::ScratchDir dir;
  const auto made = run(dir, "data", {"skeletons", "--data", test::shared_dir() / "data", "-o", dir / "skeletons.json"});
  ASSERT_EQ(made.rc, 0) << made.err;
  EXPECT_NE(made.out.find("27 skeletons of 23 people"), std::string::npos) << made.out;
  EXPECT_NE(made.out.find("| **mean** |"), std::string::npos) << made.out;
  const usolver::fit::SkeletonSamples remade = usolver::fit::load_skeleton_samples(dir / "skeletons.json"),
                                      shipped = usolver::fit::load_skeleton_samples(usolver::fit::default_skeleton_samples_path());
  ASSERT_EQ(remade.samples.size(), shipped.samples.size());
  EXPECT_EQ(remade.joints, shipped.joints);
  for (std::size_t i = 0; i < shipped.samples.size(); ++i) {
    EXPECT_EQ(remade.samples[i].subject, shipped.samples[i].subject);
    EXPECT_EQ(remade.samples[i].source, shipped.samples[i].source);
    for (std::size_t j = 0; j < shipped.joints.size(); ++j)
      EXPECT_LT((remade.samples[i].bones_mm[j] - shipped.samples[i].bones_mm[j]).norm(), 0.01) << shipped.samples[i].source;
  }
}

// Issue 28 item 3: skeleton given. The stage's own skeleton (the take's ASF, or a BVH of the
// profile's skeleton) gives the bones; only the markers are calibrated; solve takes it too.
TEST(Tools, CalibrateAndSolveTakeTheStagesSkeleton) {
  USOLVER_REQUIRE_SHARED();
  test::ScratchDir dir;
  const auto real = test::shared_dir() / "data/real/cmu-01_01";
  const auto cal = run(dir, "calibrate", {real / "01_01.c3d", "-o", dir / "actor.json", "--skeleton", real / "01.asf", "--end", "1200"}, 120s);
  ASSERT_EQ(cal.rc, 0) << cal.err;
  EXPECT_NE(cal.err.find("only the markers were calibrated"), std::string::npos) << cal.err;
  using namespace usolver::motion;
  const auto bones = profile_bones_of_file(real / "01.asf", load_skeleton_profile(default_skeleton_profile_path()));
  const usolver::fit::Actor actor = usolver::fit::load_actor(dir / "actor.json");
  ASSERT_EQ(actor.body.bone_mm.size(), bones.size());
  for (std::size_t j = 0; j < bones.size(); ++j) EXPECT_LT((actor.body.bone_mm[j] - bones[j]).norm(), 0.1) << actor.joints[j];
  const auto solved = run(dir, "solve", {real / "01_01.c3d", "-o", dir / "a.bvh", "--solver", "ik", "--calibrate", "--skeleton", real / "01.asf"}, 180s);
  ASSERT_EQ(solved.rc, 0) << solved.err;
  EXPECT_NE(solved.err.find("on the bones of"), std::string::npos) << solved.err;
  // The BVH usolver-solve writes is a skeleton file too (the profile's joints, ASF axes, cm).
  const auto from_bvh = run(dir, "calibrate", {real / "01_01.c3d", "-o", dir / "b.json", "--skeleton", dir / "a.bvh", "--end", "1200"}, 120s);
  ASSERT_EQ(from_bvh.rc, 0) << from_bvh.err;
  const auto bvh_bones = profile_bones_of_file(dir / "a.bvh", load_skeleton_profile(default_skeleton_profile_path()));
  const usolver::fit::Actor b = usolver::fit::load_actor(dir / "b.json");
  for (std::size_t j = 0; j < bvh_bones.size(); ++j) EXPECT_LT((b.body.bone_mm[j] - bvh_bones[j]).norm(), 0.1) << b.joints[j];
  const auto wrong = run(dir, "calibrate", {real / "01_01.c3d", "-o", dir / "c.json", "--skeleton", real / "01_01.amc"});
  EXPECT_EQ(wrong.rc, 3);
  EXPECT_NE(wrong.err.find("expected a skeleton file ending in .asf or .bvh"), std::string::npos) << wrong.err;
}

// Issue 30, finding "garbage calibrated": usolver-calibrate wrote actors for random markers with
// exit 0. The demo capture's labels over random positions in a 2 m cube: exit 3, with the reason.
TEST(Tools, CalibrateRefusesATakeOfRandomMarkers) {
  test::ScratchDir dir;
  usolver::C3dTake take = usolver::read_c3d(demo_capture());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> in_cube(-1000.f, 1000.f);
  take.frame_count = 600;
  take.positions_mm.resize(static_cast<std::size_t>(take.frame_count * take.point_count * 3));
  take.valid.assign(static_cast<std::size_t>(take.frame_count * take.point_count), 1);
  for (auto& v : take.positions_mm) v = 1000.f + in_cube(rng);
  usolver::write_c3d(dir / "random.c3d", take);
  const auto cal = run(dir, "calibrate", {dir / "random.c3d", "-o", dir / "actor.json"}, 120s);
  EXPECT_EQ(cal.rc, 3) << cal.err;
  EXPECT_NE(cal.err.find("no plausible actor"), std::string::npos) << cal.err;
  EXPECT_FALSE(fs::exists(dir / "actor.json"));
}

TEST(Tools, CalibrateWritesAnActorThatSolveUses) {
  test::ScratchDir dir;
  const auto cal = run(dir, "calibrate", {demo_capture(), "-o", dir / "actor.json", "--name", "cmu-01", "--start", "100", "--end", "1600"}, 120s);
  ASSERT_EQ(cal.rc, 0) << cal.err;
  EXPECT_NE(cal.out.find("frames 100..1600 on 60 frames picked for pose variety"), std::string::npos) << cal.out;
  EXPECT_NE(cal.out.find("| LANK | ltibia |"), std::string::npos) << cal.out;
  const usolver::fit::Actor actor = usolver::fit::load_actor(dir / "actor.json");
  EXPECT_EQ(actor.name, "cmu-01");
  EXPECT_EQ(actor.markers.size(), 41u);
  EXPECT_LT(actor.rms_mm, 15.0);

  const auto with = run(dir, "solve", {demo_capture(), "-o", dir / "a.csv", "--solver", "ik", "--actor", dir / "actor.json"}, 120s);
  ASSERT_EQ(with.rc, 0) << with.err;
  EXPECT_NE(with.err.find("solving with the actor"), std::string::npos) << with.err;
  EXPECT_LT(check_solved_csv(dir / "a.csv"), 150.0);
  const auto self = run(dir, "solve", {demo_capture(), "-o", dir / "b.csv", "--solver", "ik", "--calibrate"}, 120s);
  ASSERT_EQ(self.rc, 0) << self.err;
  EXPECT_NE(self.err.find("calibrated the actor on"), std::string::npos) << self.err;
  EXPECT_LT(check_solved_csv(dir / "b.csv"), 150.0);
  // A network takes the actor's bones: its pose is forward kinematics on them (issue 28 item 4).
  const auto net = run(dir, "solve", {demo_capture(), "-o", dir / "c.csv", "--solver", "resnet", "--actor", dir / "actor.json"}, 120s);
  ASSERT_EQ(net.rc, 0) << net.err;
  EXPECT_NE(net.err.find("solving with the actor"), std::string::npos) << net.err;
  EXPECT_LT(check_solved_csv(dir / "c.csv"), 150.0);

  std::ofstream(dir / "broken.json") << "{\"format\": \"usolver-actor\", \"version\": 2}";
  const auto bad = run(dir, "solve", {demo_capture(), "-o", dir / "d.csv", "--solver", "ik", "--actor", dir / "broken.json"});
  EXPECT_EQ(bad.rc, 3);
  EXPECT_NE(bad.err.find("broken.json: the header: expected version 1, got 2"), std::string::npos) << bad.err;
  EXPECT_EQ(run(dir, "calibrate", {demo_capture(), "-o", dir / "x.json", "--start", "5", "--end", "9999999"}).rc, 3);
}

// usolver-calibrate and usolver-solve --calibrate are one calibration, guided by the streaming
// model's joints unless --markers-only; the guide must be a causal model.
TEST(Tools, CalibrateAndSolveCalibrateShareTheGuidedCalibration) {
  test::ScratchDir dir;
  const auto cal = run(dir, "calibrate", {demo_capture(), "-o", dir / "guided.json"}, 120s);
  ASSERT_EQ(cal.rc, 0) << cal.err;
  EXPECT_NE(cal.err.find("guide the calibration"), std::string::npos) << cal.err;
  EXPECT_NE(usolver::fit::load_actor(dir / "guided.json").source.find("guided by U-Solver's joints"), std::string::npos);
  const auto only = run(dir, "calibrate", {demo_capture(), "-o", dir / "markers.json", "--markers-only"}, 120s);
  ASSERT_EQ(only.rc, 0) << only.err;
  EXPECT_EQ(only.err.find("guide the calibration"), std::string::npos) << only.err;
  const usolver::fit::Actor guided = usolver::fit::load_actor(dir / "guided.json"), markers = usolver::fit::load_actor(dir / "markers.json");
  EXPECT_NE(markers.source.find("markers only"), std::string::npos) << markers.source;
  double moved = 0;  // the guide moves the joints the markers leave free
  for (std::size_t j = 0; j < guided.body.bone_mm.size(); ++j) moved = std::max(moved, (guided.body.bone_mm[j] - markers.body.bone_mm[j]).norm());
  EXPECT_GT(moved, 5.0);
  // usolver-solve --calibrate finds the same actor (the same residual, printed to 0.1 mm).
  char rms[64];
  std::snprintf(rms, sizeof rms, "RMS residual %.1f mm", guided.rms_mm);
  const auto solve = run(dir, "solve", {demo_capture(), "-o", dir / "a.csv", "--solver", "ik", "--calibrate"}, 180s);
  ASSERT_EQ(solve.rc, 0) << solve.err;
  EXPECT_NE(solve.err.find(rms), std::string::npos) << rms << " in " << solve.err;
  const auto window = run(dir, "calibrate", {demo_capture(), "-o", dir / "x.json", "--guide", usolver::network::shipped_model(usolver::network::kWindowModel)});
  EXPECT_EQ(window.rc, 3);
  EXPECT_NE(window.err.find("causal"), std::string::npos) << window.err;
  const auto stray = run(dir, "solve", {demo_capture(), "-o", dir / "b.csv", "--no-calibrate", "--markers-only"});
  EXPECT_EQ(stray.rc, 3);
  EXPECT_NE(stray.err.find("say how to calibrate"), std::string::npos) << stray.err;
}

// The actor model on a real capture: with --actor it solves as that actor, without one it
// calibrates the take first (as every solver does by default); the two actors give different solves, both where the body is.
TEST(Tools, TheActorModelSolvesWithAndWithoutAnActorFile) {
  test::ScratchDir dir;
  const auto cal = run(dir, "calibrate", {demo_capture(), "-o", dir / "actor.json", "--start", "100", "--end", "700"}, 120s);
  ASSERT_EQ(cal.rc, 0) << cal.err;
  const auto with = run(dir, "solve", {demo_capture(), "-o", dir / "a.csv", "--solver", "usolver-actor", "--actor", dir / "actor.json"}, 120s);
  ASSERT_EQ(with.rc, 0) << with.err;
  EXPECT_NE(with.err.find("solving with the actor"), std::string::npos) << with.err;
  EXPECT_LT(check_solved_csv(dir / "a.csv"), 150.0);
  const auto self = run(dir, "solve", {demo_capture(), "-o", dir / "b.csv", "--solver", "usolver-actor"}, 180s);
  ASSERT_EQ(self.rc, 0) << self.err;
  EXPECT_NE(self.err.find("calibrated the actor on"), std::string::npos) << self.err;
  EXPECT_LT(check_solved_csv(dir / "b.csv"), 150.0);
  std::ifstream a(dir / "a.csv"), b(dir / "b.csv");
  const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_NE(sa, sb);  // a 600-frame calibration and the whole take's are different actors

  // --refine moves each frame onto the markers with the actor's body: any network on the
  // shipped layout; ik is a fit to the markers already.
  const auto refined = run(dir, "solve", {demo_capture(), "-o", dir / "r.csv", "--solver", "usolver-actor", "--actor", dir / "actor.json", "--refine"}, 180s);
  ASSERT_EQ(refined.rc, 0) << refined.err;
  EXPECT_LT(check_solved_csv(dir / "r.csv"), 150.0);
  const auto stream = run(dir, "solve", {demo_capture(), "-o", dir / "s.csv", "--solver", "usolver-stream", "--refine"}, 120s);
  ASSERT_EQ(stream.rc, 0) << stream.err;
  EXPECT_LT(check_solved_csv(dir / "s.csv"), 150.0);
  const auto plain = run(dir, "solve", {demo_capture(), "-o", dir / "p.csv", "--solver", "ik", "--refine"}, 120s);
  EXPECT_EQ(plain.rc, 3);
  EXPECT_NE(plain.err.find("--refine: the ik solver has no marker refinement"), std::string::npos) << plain.err;
}

// Online calibration, replay -> live -> listen: the ik solver publishes from the first frame, the
// subject's actor is calibrated from its stream after 3 s, its new bones reach the listener as a
// new skeleton version, and Status says where the calibration stands. An actor given by file is
// used as it is.
TEST(Tools, LiveCalibratesEachSubjectOnlineAndPublishesItsSkeleton) {
  test::ScratchDir dir;
  const std::string in = "ipc://" + (dir / "in.ipc"), out = "ipc://" + (dir / "out.ipc");
  auto stream = [&](std::vector<std::string> live_args, const char* name, const char* solver = "ik") {
    live_args.insert(live_args.begin(), {"--in", in, "--out", out, "--solver", solver});
    test::Process live(tool("live"), live_args, dir / (std::string(name) + ".live.out"), dir / (std::string(name) + ".live.err"));
    test::Process listen(tool("listen"), {"--from", out, "--json", "--idle", "3", "--duration", "60"},
                         dir / (std::string(name) + ".listen.out"), dir / (std::string(name) + ".listen.err"));
    std::this_thread::sleep_for(1s);
    // 1,200 frames at twice real time: 5 s of stream.
    const auto replay = run(dir, "replay", {demo_capture(), "--to", in, "--rate", "2", "--start", "40", "--end", "1239"});
    EXPECT_EQ(replay.rc, 0) << replay.err;
    EXPECT_EQ(listen.wait(40s), 0) << listen.err();
    live.signal(SIGINT);
    EXPECT_EQ(live.wait(10s), 0) << live.err();
    return std::make_pair(nlohmann::json::parse(listen.out()), live.err());
  };
  const auto [online, online_log] = stream({}, "online");
  EXPECT_EQ(online["frames"].get<int>(), 1200) << online.dump();  // a pose for every frame, from the first
  EXPECT_GE(online["skeleton_updates"].get<int>(), 2) << online.dump();  // the template's, then the actor's
  const auto& cal = online["calibrations"]["cmu_01_01"];
  EXPECT_EQ(cal["state"], "calibrated") << online.dump();
  EXPECT_GE(cal["updates"].get<int>(), 1);
  EXPECT_LT(cal["rms_mm"].get<double>(), 15.0);
  EXPECT_EQ(cal["skeleton_version"], online["skeletons"]["cmu_01_01"]["version"]);
  EXPECT_NE(online_log.find("subject 'cmu_01_01': actor calibrated on"), std::string::npos) << online_log;

  // The actor model (issue 29 item 4): every frame, the template first, then the actor it is told.
  const auto [actor_model, actor_log] = stream({}, "actor-model", "usolver-actor");
  EXPECT_EQ(actor_model["frames"].get<int>(), 1200) << actor_model.dump();
  EXPECT_EQ(actor_model["calibrations"]["cmu_01_01"]["state"], "calibrated") << actor_model.dump();
  EXPECT_NE(actor_log.find("usolver-cmu41-actor"), std::string::npos) << actor_log;

  const auto made = run(dir, "calibrate", {demo_capture(), "-o", dir / "actor.json", "--end", "1600"}, 120s);
  ASSERT_EQ(made.rc, 0) << made.err;
  const auto [given, given_log] = stream({"--actor", "cmu_01_01=" + (dir / "actor.json")}, "given");
  EXPECT_EQ(given["frames"].get<int>(), 1200) << given.dump();
  EXPECT_EQ(given["calibrations"]["cmu_01_01"]["state"], "given") << given.dump();
  EXPECT_EQ(given_log.find("actor calibrated on"), std::string::npos) << given_log;

  std::ofstream(dir / "bad.json") << "{}";
  const auto bad = run(dir, "live", {"--in", in, "--out", out, "--solver", "ik", "--actor", "x=" + (dir / "bad.json")});
  EXPECT_EQ(bad.rc, 3);
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
}

// Every baseline through usolver-solve --solver: the same CSV contract, the pelvis on the waist.
TEST(Tools, SolveRunsEveryBaselineToTheSameCsv) {
  test::ScratchDir dir;
  for (const char* solver : {"ik", "resnet", "resnet-sg", "usolver-stream"}) {
    SCOPED_TRACE(solver);
    const auto r = run(dir, "solve", {demo_capture(), "-o", dir / "take.csv", "--solver", solver}, 120s);
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.err.find(std::string("with ") + solver), std::string::npos) << r.err;
    EXPECT_LT(check_solved_csv(dir / "take.csv"), 150.0);
  }
  EXPECT_EQ(run(dir, "solve", {demo_capture(), "-o", dir / "x.csv", "--solver", "nope"}).rc, 2);
  // A model file of another architecture than the solver's is bad input, named.
  const auto wrong = run(dir, "solve", {demo_capture(), "-o", dir / "x.csv", "--solver", "usolver", "--model",
                                        (test::source_dir() / "solver/models/resnet-cmu41.safetensors").string()});
  EXPECT_EQ(wrong.rc, 3);
  EXPECT_NE(wrong.err.find("resnet-cmu41.safetensors: a resnet model"), std::string::npos) << wrong.err;
}

// usolver-eval and usolver-compare on the real data (a short run: one synthetic take): the
// table, the JSON and the robustness SVG with a line per solver and noise.
TEST(Tools, EvalAndCompareScoreTheBaselines) {
  USOLVER_REQUIRE_SHARED();
  test::ScratchDir dir;
  const std::string data = (test::shared_dir() / "data").string();
  const auto eval = run(dir, "eval", {"--solver", "ik", "--max-takes", "1", "--data", data, "--json", dir / "ik.json"}, 300s);
  ASSERT_EQ(eval.rc, 0) << eval.err;
  EXPECT_NE(eval.out.find("| real cmu-01_01 (Vicon markers vs Vicon solve) | real | live |"), std::string::npos) << eval.out;
  const auto scores = nlohmann::json::parse(std::ifstream(dir / "ik.json"));
  // clean and paper noise x (offline, live), three real takes x (offline, live), calibrated x 4.
  ASSERT_EQ(scores["results"].size(), 14u);
  EXPECT_LT(scores["results"][4]["mpjpe_mm"].get<double>(), 50.0);  // the fit on a real take, cross-actor
  EXPECT_EQ(scores["results"][10]["protocol"], "calibrated");
  EXPECT_NE(eval.out.find("| real cmu-05_13 (Vicon markers vs Vicon solve) | real | calibrated |"), std::string::npos) << eval.out;

  const auto compare = run(dir, "compare", {"--solvers", "ik,resnet", "--max-takes", "1", "--curve-takes", "1", "--data", data,
                                            "--robustness", dir / "curve.svg", "--json", dir / "all.json"}, 600s);
  ASSERT_EQ(compare.rc, 0) << compare.err;
  EXPECT_NE(compare.out.find("| resnet | 621775 | 222016 | real cmu-01_01 | live |"), std::string::npos) << compare.out;
  const auto all = nlohmann::json::parse(std::ifstream(dir / "all.json"));
  // Each: (synthetic, 3 real) x (offline, live) + 4 calibrated (a network's pose on the actor's bones).
  EXPECT_EQ(all["table"].size(), 24u);
  EXPECT_EQ(all["robustness"].size(), 30u);  // 3 noises x 5 values x 2 solvers
  std::ifstream svg_in(dir / "curve.svg");
  const std::string svg((std::istreambuf_iterator<char>(svg_in)), std::istreambuf_iterator<char>());
  std::size_t lines = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++lines;
  EXPECT_EQ(lines, 6u);

  // Another model file for a solver, and the offline protocol alone (what Table 5 is made with).
  const std::string resnet = (test::source_dir() / "solver/models/resnet-cmu41.safetensors").string();
  const auto offline = run(dir, "compare", {"--solvers", "resnet=" + resnet + ",usolver-no-acc", "--offline", "--max-takes", "1",
                                            "--data", data, "--json", dir / "offline.json"}, 300s);
  ASSERT_EQ(offline.rc, 0) << offline.err;
  EXPECT_NE(offline.out.find("| resnet (resnet-cmu41) | 621775 | 222016 | real cmu-01_01 | offline |"), std::string::npos) << offline.out;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir / "offline.json"))["table"].size(), 8u);  // 2 solvers x 4 data, offline
  const auto unknown = run(dir, "compare", {"--solvers", "holden=" + resnet});
  EXPECT_EQ(unknown.rc, 2);
  EXPECT_NE(unknown.err.find("no solver named 'holden'"), std::string::npos) << unknown.err;
}

// usolver-report on the real paired take, looked at by a browser: headless Chromium renders the
// page to a PNG, which must show the solved (blue) and ground-truth (orange) drawings.
TEST(Tools, ReportOfARealSolveRendersInChromium) {
  const auto real = test::shared_dir() / "data/real/cmu-01_01";
  if (!fs::exists(real)) GTEST_SKIP() << "needs ../shared/data/real/cmu-01_01 (not present)";
  const fs::path chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) GTEST_SKIP() << "needs Debian's chromium package (scripts/setup.sh installs it)";
  test::ScratchDir dir;
  const auto html = dir / "report.html";
  const auto r = run(dir, "report", {real / "01_01.c3d", "-o", html, "--asf", real / "01.asf", "--amc", real / "01_01.amc",
                                     "--truth-start", "40", "--frames", "500,1500", "--joint", "rwrist"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto at = r.err.find("MPJPE ");
  ASSERT_NE(at, std::string::npos) << r.err;
  // The shipped model on real Vicon markers against the Vicon solve (model card: 21.6 mm).
  EXPECT_LT(std::stod(r.err.substr(at + 6)), 35.0) << r.err;
  const auto png = dir / "report.png";
  test::Process browser(chromium.string(), {"--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                                            "--user-data-dir=" + (dir / "chromium"), "--screenshot=" + png,
                                            "--window-size=1300,2400", "file://" + html},
                        dir / "chromium.out", dir / "chromium.err");
  ASSERT_EQ(browser.wait(60s), 0) << browser.err();
  const auto image = test::read_png(png);
  ASSERT_EQ(image.width, 1300);
  ASSERT_EQ(image.height, 2400);
  std::size_t inked = 0, blue = 0, orange = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const auto* p = image.pixel(x, y);
      inked += p[0] < 230 || p[1] < 230 || p[2] < 230;
      blue += p[2] > 150 && p[0] < 90 && p[1] < 140;   // the solve, #1f5fbf
      orange += p[0] > 200 && p[1] > 90 && p[1] < 190 && p[2] < 120;  // the ground truth, #e07b00
    }
  const double pixels = static_cast<double>(image.width) * image.height;
  EXPECT_GT(inked / pixels, 0.02) << "the page rendered blank";
  EXPECT_GT(blue, 2000u);
  EXPECT_GT(orange, 500u);
}

// Issue 21 item 5: with CURVE, usolver-live takes frames from keyed sources only and serves keyed
// receivers only; a stranger's key or no key at all gets nothing and injects nothing.
TEST(Tools, CurveAdmitsKeyedSourcesAndReceiversOnly) {
  test::ScratchDir dir;
  fs::create_directories(dir / "clients");
  const std::string clients = dir / "clients", keys = dir.path().string();
  for (const auto& [name, where] : std::vector<std::pair<std::string, std::string>>{
           {"live", keys}, {"source", clients}, {"receiver", clients}, {"stranger", keys}}) {
    const auto made = run(dir, "keygen", {name, "-o", where});
    ASSERT_EQ(made.rc, 0) << made.err;
    EXPECT_EQ(made.out.size(), 41u);  // the public key, printed
  }
  fs::rename(dir / "clients/source.key_secret", dir / "source.key_secret");  // secrets stay with their owners
  fs::rename(dir / "clients/receiver.key_secret", dir / "receiver.key_secret");
  EXPECT_EQ(run(dir, "keygen", {"live", "-o", keys}).rc, 3);  // never overwrites a key by accident
  const std::string in = "ipc://" + (dir / "in.ipc"), out = "ipc://" + (dir / "out.ipc");
  const std::string server = dir / "live.key";
  auto as = [&](const std::string& who) { return std::vector<std::string>{"--curve-key", dir / (who + ".key_secret"), "--curve-server", server}; };
  test::Process live(tool("live"), {"--in", in, "--out", out, "--json", "--solver", "cluster", "--curve-key",
                                    dir / "live.key_secret", "--curve-clients", clients},
                     dir / "live.out", dir / "live.err");
  auto listener = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args{"--from", out, "--json", "--duration", "12", "--idle", "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<test::Process>(tool("listen"), args, dir / (name + ".out"), dir / (name + ".err"));
  };
  auto keyed = listener("keyed", as("receiver")), stranger = listener("stranger", as("stranger")), plain = listener("plain", {});
  std::this_thread::sleep_for(1s);
  auto replay_as = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args{demo_capture(), "--to", in, "--start", "40", "--end", "279", "--rate", "2", "--wait", "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return test::run_to_end(tool("replay"), args, dir / ("replay-" + name + ".out"), dir / ("replay-" + name + ".err"), 60s);
  };
  EXPECT_EQ(replay_as("stranger", as("stranger")).rc, 0);
  EXPECT_EQ(replay_as("plain", {}).rc, 0);
  const auto keyed_replay = replay_as("source", as("source"));
  EXPECT_EQ(keyed_replay.rc, 0) << keyed_replay.err;
  EXPECT_EQ(keyed->wait(30s), 0) << keyed->err();
  EXPECT_EQ(stranger->wait(30s), 0) << stranger->err();
  EXPECT_EQ(plain->wait(30s), 0) << plain->err();
  live.signal(SIGINT);
  ASSERT_EQ(live.wait(10s), 0) << live.err();
  const auto summary = nlohmann::json::parse(live.out());
  EXPECT_EQ(summary["frames_in"], 240) << "only the keyed source's frames came in";
  EXPECT_EQ(nlohmann::json::parse(keyed->out())["frames"].get<int>() + nlohmann::json::parse(keyed->out())["dropped"].get<int>(), 240);
  EXPECT_EQ(nlohmann::json::parse(stranger->out())["frames"], 0);
  EXPECT_GT(nlohmann::json::parse(stranger->out())["refused_handshakes"], 0);
  EXPECT_EQ(nlohmann::json::parse(plain->out())["frames"], 0);
  EXPECT_NE(live.err().find("refused a CURVE client"), std::string::npos) << live.err();
  // A public key alone is not this side's key pair: said, exit 3.
  const auto wrong = run(dir, "listen", {"--from", out, "--duration", "1", "--curve-key", server, "--curve-server", server});
  EXPECT_EQ(wrong.rc, 3);
  EXPECT_NE(wrong.err.find("expected this side's secret key"), std::string::npos) << wrong.err;
}

// Issue 30, finding 2, end to end: a receiver whose key file is removed while it listens is cut
// off within about 2 s and stays refused; a receiver still admitted keeps getting poses.
TEST(Tools, ARevokedReceiverIsCutOffWhileAnAdmittedOneStays) {
  test::ScratchDir dir;
  fs::create_directories(dir / "clients");
  const std::string clients = dir / "clients", keys = dir.path().string();
  for (const auto& [name, where] : std::vector<std::pair<std::string, std::string>>{
           {"live", keys}, {"source", clients}, {"revoked", clients}, {"kept", clients}})
    ASSERT_EQ(run(dir, "keygen", {name, "-o", where}).rc, 0);
  for (const char* who : {"source", "revoked", "kept"})
    fs::rename(fs::path(clients) / (std::string(who) + ".key_secret"), fs::path(keys) / (std::string(who) + ".key_secret"));
  const std::string in = "ipc://" + (dir / "in.ipc"), out = "ipc://" + (dir / "out.ipc"), server = dir / "live.key";
  auto as = [&](const std::string& who) { return std::vector<std::string>{"--curve-key", dir / (who + ".key_secret"), "--curve-server", server}; };
  test::Process live(tool("live"), {"--in", in, "--out", out, "--solver", "cluster", "--curve-key", dir / "live.key_secret",
                                    "--curve-clients", clients}, dir / "live.out", dir / "live.err");
  auto listener = [&](const std::string& name) {
    std::vector<std::string> args{"--from", out, "--json", "--duration", "10"};
    const auto key = as(name);
    args.insert(args.end(), key.begin(), key.end());
    return std::make_unique<test::Process>(tool("listen"), args, dir / (name + ".out"), dir / (name + ".err"));
  };
  auto revoked = listener("revoked"), kept = listener("kept");
  std::vector<std::string> replay_args{demo_capture(), "--to", in, "--rate", "1", "--loop", "--wait", "1"};
  const auto source = as("source");
  replay_args.insert(replay_args.end(), source.begin(), source.end());
  test::Process replay(tool("replay"), replay_args, dir / "replay.out", dir / "replay.err");
  std::this_thread::sleep_for(3s);
  fs::remove(fs::path(clients) / "revoked.key");
  EXPECT_EQ(revoked->wait(30s), 0) << revoked->err();
  EXPECT_EQ(kept->wait(30s), 0) << kept->err();
  replay.signal(SIGINT);
  EXPECT_EQ(replay.wait(10s), 0) << replay.err();
  live.signal(SIGINT);
  ASSERT_EQ(live.wait(10s), 0) << live.err();
  const int revoked_frames = nlohmann::json::parse(revoked->out())["frames"], kept_frames = nlohmann::json::parse(kept->out())["frames"];
  EXPECT_GT(kept_frames, 600) << "the admitted receiver lost its poses";  // ~1,000 in 10 s at 120 Hz, less the start
  // Revoked 3 s into the 10: it had at most about 5 s of them.
  EXPECT_LT(revoked_frames, kept_frames * 65 / 100) << revoked_frames << " against " << kept_frames;
  EXPECT_NE(live.err().find("revoked"), std::string::npos) << live.err();
  EXPECT_NE(live.err().find("refused a CURVE client"), std::string::npos) << "the revoked key was not refused again";
}

// Issue 21 item 6: two subjects, two workers (sharded by subject name) behind usolver-proxy, one
// listener on the proxy: every frame of both, each solved by its own worker.
// Issue 30, finding "stale poses after a proxy restart": with the proxy down 5 s the listener's
// end-to-end p99 was 4.9 s once it came back (the worker's connecting socket had queued them).
// Now nothing is queued for an absent proxy, and no pose over a second old reaches a receiver.
TEST(Tools, AfterAProxyOutageNoReceiverGetsOldPoses) {
  test::ScratchDir dir;
  // TCP, as on a stage: the worker's connecting socket keeps its pipe (and would queue) while it reconnects.
  const std::string in = "ipc://" + (dir / "in.ipc"), workers = test::free_loopback_endpoint(), out = "ipc://" + (dir / "out.ipc");
  const std::vector<std::string> proxy_args{"--workers", workers, "--out", out};
  auto proxy = std::make_unique<test::Process>(tool("proxy"), proxy_args, dir / "proxy1.out", dir / "proxy1.err");
  test::Process live(tool("live"), {"--in", in, "--out", workers, "--out-connect", "--solver", "cluster"}, dir / "live.out", dir / "live.err");
  test::Process listen(tool("listen"), {"--from", out, "--json", "--duration", "11"}, dir / "listen.out", dir / "listen.err");
  test::Process replay(tool("replay"), {demo_capture(), "--to", in, "--rate", "1", "--loop", "--wait", "1"}, dir / "replay.out",
                       dir / "replay.err");
  std::this_thread::sleep_for(3s);
  proxy->signal(SIGINT);
  ASSERT_EQ(proxy->wait(5s), 0) << proxy->err();
  std::this_thread::sleep_for(3s);  // the worker keeps solving 120 poses a second into nowhere
  proxy = std::make_unique<test::Process>(tool("proxy"), proxy_args, dir / "proxy2.out", dir / "proxy2.err");
  EXPECT_EQ(listen.wait(30s), 0) << listen.err();
  for (auto* p : {&replay, &live}) p->signal(SIGINT);
  EXPECT_EQ(replay.wait(10s), 0);
  EXPECT_EQ(live.wait(10s), 0) << live.err();
  proxy->signal(SIGINT);
  EXPECT_EQ(proxy->wait(5s), 0);
  const auto summary = nlohmann::json::parse(listen.out());
  EXPECT_GT(summary["frames"].get<int>(), 300) << "no poses after the proxy came back";
  EXPECT_EQ(summary["stale"], 0) << "poses queued while the proxy was away reached the receiver";
  EXPECT_LT(summary["end_to_end_latency_ms"]["max"].get<double>(), 1000.0) << listen.out();
}

TEST(Tools, ShardedWorkersBehindOneProxyDeliverEveryFrame) {
  test::ScratchDir dir;
  const std::string in = "ipc://" + (dir / "in.ipc"), workers = "ipc://" + (dir / "workers.ipc"), out = "ipc://" + (dir / "out.ipc");
  std::string base = "actor";  // a base name whose two copies land on different workers
  while (subject_shard(base + "-1", 2) == subject_shard(base + "-2", 2)) base += "x";
  test::Process proxy(tool("proxy"), {"--workers", workers, "--out", out, "--json"}, dir / "proxy.out", dir / "proxy.err");
  std::vector<std::unique_ptr<test::Process>> live;
  for (int i = 0; i < 2; ++i) {
    std::vector<std::string> args{"--in", in, "--out", workers, "--out-connect", "--shard", std::to_string(i) + "/2", "--json"};
    if (i == 1) args.insert(args.end(), {"--name", "stage-b"});  // named (issue 29 item 4); worker 0 keeps live-0
    live.push_back(std::make_unique<test::Process>(tool("live"), args, dir / ("live" + std::to_string(i) + ".out"),
                                                   dir / ("live" + std::to_string(i) + ".err")));
  }
  test::Process listen(tool("listen"), {"--from", out, "--json", "--idle", "3", "--duration", "60"}, dir / "listen.out", dir / "listen.err");
  std::this_thread::sleep_for(2s);
  const auto replay = run(dir, "replay", {demo_capture(), "--to", in, "--start", "40", "--end", "279", "--subjects", "2", "--subject", base});
  ASSERT_EQ(replay.rc, 0) << replay.err;
  ASSERT_EQ(listen.wait(30s), 0) << listen.err();
  for (auto& w : live) w->signal(SIGINT);
  for (auto& w : live) ASSERT_EQ(w->wait(10s), 0) << w->err();
  proxy.signal(SIGTERM);
  ASSERT_EQ(proxy.wait(5s), 0) << proxy.err();
  const auto summary = nlohmann::json::parse(listen.out());
  EXPECT_EQ(summary["frames"], 480) << listen.out();
  EXPECT_EQ(summary["dropped"], 0);
  EXPECT_EQ(summary["publisher_restarts"], 0) << "two workers' start times are not a restart";
  EXPECT_EQ(summary["publishers"], nlohmann::json::array({"live-0", "stage-b"}));
  EXPECT_EQ(summary["subjects"], nlohmann::json::array({base + "-1", base + "-2"}));
  EXPECT_EQ(summary["skeletons"].size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const auto w = nlohmann::json::parse(live[i]->out());
    EXPECT_EQ(w["poses_out"], 240) << "worker " << i << " solves its one subject, every frame";
    EXPECT_EQ(w["other_shards"], 240) << "and leaves the other's frames";
  }
  EXPECT_GT(nlohmann::json::parse(proxy.out())["messages_from_workers"].get<int>(), 480);  // poses, skeletons, statuses
}
