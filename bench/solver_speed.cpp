// usolver-bench-solver: the solve alone (Google Benchmark). Per window through the network at
// batch 1 (what the live pipeline does for every pose) and at batch 16 (offline throughput), the
// PoseSolver interface per pose for both solvers, the streaming model per frame (with its FLOP
// rate against a matrix product's), and the plugin C ABI round trip per frame.
// Windows come from the bundled real capture cmu_01_01.
#include <benchmark/benchmark.h>
#include "usolver/replay/demo_capture.hpp"

#include "usolver.h"
#include "usolver/fit/rigid_pose.hpp"
#include "usolver/network/streaming_model.hpp"
#include "usolver/network/take_solver.hpp"
#include "usolver/network/usolver_model.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/solver/cluster_solver.hpp"
#include "usolver/solver/network_solver.hpp"

namespace {

using namespace usolver;

// The demo capture in the shipped model's slot order, loaded once.
struct Capture {
  C3dTake c3d = read_c3d(demo_capture_path());
  network::UsolverModel model = network::UsolverModel::load(default_model_path());
  motion::MarkerTrajectories slotted;
  Capture() {
    std::vector<std::string> missing;
    slotted = motion::to_model_slots({c3d.labels, static_cast<int>(c3d.frame_count), c3d.positions_mm, c3d.valid},
                                      model.info().markers, &missing);
  }
  int markers() const { return slotted.marker_count(); }
  // Window of T frames starting at frame `first` (wrapping over the take).
  const float* positions(int first) const { return &slotted.positions_mm[static_cast<std::size_t>(first) * markers() * 3]; }
  const std::uint8_t* observed(int first) const { return &slotted.valid[static_cast<std::size_t>(first) * markers()]; }
};

Capture& capture() {
  static Capture c;
  return c;
}

void NetworkWindow(benchmark::State& state) {
  auto& c = capture();
  network::configure_torch(static_cast<int>(state.range(1)));
  const int batch = static_cast<int>(state.range(0)), T = c.model.frames(), J = c.model.info().config.joints;
  const int windows = (c.slotted.frame_count - T) / T;
  // batch consecutive, non-overlapping windows laid out one after another
  std::vector<float> x(static_cast<std::size_t>(batch) * T * c.markers() * 3);
  std::vector<std::uint8_t> obs(static_cast<std::size_t>(batch) * T * c.markers());
  std::vector<float> y(static_cast<std::size_t>(batch) * T * J * 9);
  int w = 0;
  for (auto _ : state) {
    for (int b = 0; b < batch; ++b, w = (w + 1) % windows) {
      std::copy_n(c.positions(w * T), T * c.markers() * 3, &x[static_cast<std::size_t>(b) * T * c.markers() * 3]);
      std::copy_n(c.observed(w * T), T * c.markers(), &obs[static_cast<std::size_t>(b) * T * c.markers()]);
    }
    c.model.solve(batch, x.data(), obs.data(), y.data());
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["windows/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * batch, benchmark::Counter::kIsRate);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * batch * T, benchmark::Counter::kIsRate);
}
BENCHMARK(NetworkWindow)->ArgNames({"batch", "threads"})->Args({1, 1})->Args({1, 2})->Args({16, 1})->Args({16, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// The streaming model, one frame at a time as the live pipeline runs it (one core, no LibTorch):
// the per-frame cost that has to fit the capture's frame period.
void StreamingFrame(benchmark::State& state) {
  auto& c = capture();
  const network::StreamingModel model = network::StreamingModel::load(default_streaming_model_path());
  network::StreamState stream(model);
  std::vector<float> y(static_cast<std::size_t>(model.info().config.joints) * 9);
  int t = 0;
  for (auto _ : state) {
    network::solve_next_frame(model, stream, c.positions(t), c.observed(t), y.data());
    benchmark::DoNotOptimize(y.data());
    t = (t + 1) % c.slotted.frame_count;
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["MFLOP/frame"] = model.flops_per_frame() / 1e6;
  state.counters["GFLOP/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * model.flops_per_frame() / 1e9,
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(StreamingFrame)->Unit(benchmark::kMicrosecond)->UseRealTime();

// One rigid skeleton out (issue 28 item 4): the streaming model's frame made forward kinematics
// on the reference bones (fit::RigidPoseFitter), as the engine does to every pose it publishes
// from a network. Compare with StreamingFrame, the solve it follows.
void RigidPoseFrame(benchmark::State& state) {
  auto& c = capture();
  const network::StreamingModel model = network::StreamingModel::load(default_streaming_model_path());
  const network::ModelInfo& info = model.info();
  network::StreamState stream(model);
  const int J = info.config.joints, F = 240;
  std::vector<float> solved(static_cast<std::size_t>(F) * J * 9), y(static_cast<std::size_t>(J) * 9);
  for (int t = 0; t < F; ++t) network::solve_next_frame(model, stream, c.positions(t), c.observed(t), &solved[static_cast<std::size_t>(t) * J * 9]);
  std::vector<motion::Vec3> bones;
  for (int j = 0; j < J; ++j) bones.emplace_back(info.rest_offsets_mm[j * 3], info.rest_offsets_mm[j * 3 + 1], info.rest_offsets_mm[j * 3 + 2]);
  fit::RigidPoseFitter fitter(info.parents, bones);
  int t = 0;
  for (auto _ : state) {
    std::copy_n(&solved[static_cast<std::size_t>(t) * J * 9], J * 9, y.data());
    fitter.fit(y.data());
    benchmark::DoNotOptimize(y.data());
    t = (t + 1) % F;
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(RigidPoseFrame)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The FLOP-bound reference: a 512 x 512 matrix product through LibTorch's BLAS, one thread.
void MatmulPeak(benchmark::State& state) {
  network::configure_torch(1);
  double gflops = 0;
  for (auto _ : state) gflops = network::measure_matmul_gflops();
  state.counters["GFLOP/s"] = gflops;
}
BENCHMARK(MatmulPeak)->Unit(benchmark::kMillisecond)->Iterations(3);

// One live pose through the PoseSolver interface: the solve of the newest window, target = last.
void PoseSolverPose(benchmark::State& state, bool network_solver) {
  auto& c = capture();
  auto solver = network_solver ? make_network_solver(default_model_path(), 1) : make_cluster_solver(load_marker_profile(default_profile_path()));
  std::vector<std::string> missing;
  const auto slotted = motion::to_model_slots({c.c3d.labels, static_cast<int>(c.c3d.frame_count), c.c3d.positions_mm, c.c3d.valid},
                                               solver->marker_slots(), &missing);
  const int T = solver->window_frames(), M = slotted.marker_count();
  PoseFrame pose;
  int first = 0;
  for (auto _ : state) {
    const MarkerWindow w{T, M, &slotted.positions_mm[static_cast<std::size_t>(first) * M * 3], &slotted.valid[static_cast<std::size_t>(first) * M]};
    benchmark::DoNotOptimize(solver->solve(w, T - 1, pose));
    first = (first + 1) % (slotted.frame_count - T);
  }
}
BENCHMARK_CAPTURE(PoseSolverPose, usolver, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(PoseSolverPose, cluster, false)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The C ABI round trip per frame (push a labelled frame, wait for its pose), cluster solver so
// the solve itself is small next to the crossing, the copies and the thread hand-offs.
void CApiPushTake(benchmark::State& state) {
  auto& c = capture();
  const usolver_api* api = usolver_get_api(USOLVER_ABI_VERSION);
  usolver_options o;
  api->default_options(&o);
  o.solver = "cluster";
  usolver_engine* engine = nullptr;
  if (api->create(nullptr, "unreal", &o, &engine) != USOLVER_OK) {
    state.SkipWithError(api->last_error());
    return;
  }
  std::vector<const char*> names;
  for (const auto& l : c.c3d.labels) names.push_back(l.c_str());
  std::vector<std::uint8_t> validity;  // C3D: 1 = measured; the ABI: USOLVER_MARKER_VALID = 0
  for (auto v : c.c3d.valid) validity.push_back(v ? USOLVER_MARKER_VALID : USOLVER_MARKER_MISSING);
  std::vector<usolver_joint_pose> joints(64);
  usolver_pose pose{};
  pose.struct_size = sizeof pose;
  pose.joints = joints.data();
  pose.joint_capacity = 64;
  std::int64_t frame = 0;
  for (auto _ : state) {
    const auto t = frame % c.c3d.frame_count;
    usolver_marker_frame f{"bench", ++frame, 0, 0, static_cast<std::uint32_t>(c.c3d.point_count), names.data(),
                           c.c3d.position(t, 0), validity.data() + t * c.c3d.point_count, nullptr};
    api->push_frame(engine, &f);
    while (api->take_next_pose(engine, 100, &pose) != USOLVER_OK) {
    }
  }
  api->destroy(engine);
}
BENCHMARK(CApiPushTake)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
