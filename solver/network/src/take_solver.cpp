#include "usolver/network/take_solver.hpp"

#include <algorithm>
#include <cstring>
#include <thread>

namespace usolver::network {

std::vector<float> solve_stream(const StreamingModel& model, const motion::MarkerTrajectories& s, int threads, const ActorOffsets* actor) {
  const int M = s.marker_count(), J = model.info().config.joints, F = s.frame_count;
  const int warm_up = model.info().config.receptive_field();
  std::vector<float> y(static_cast<std::size_t>(F) * J * 9, 0.f);
  const int pieces = std::clamp(threads, 1, std::max(1, F / (4 * warm_up)));  // warm-up stays a small share
  // Equal work per piece: every piece but the first also solves its warm-up frames, so the first
  // takes `share` frames and the others share - warm_up.
  const std::int64_t share = (static_cast<std::int64_t>(F) + static_cast<std::int64_t>(pieces - 1) * warm_up) / pieces;
  auto boundary = [&](int piece) {
    return piece == 0 ? 0 : piece == pieces ? F : static_cast<int>(share + (piece - 1) * (share - warm_up));
  };
  auto solve_piece = [&](int piece) {
    const int first = boundary(piece), end = boundary(piece + 1);
    StreamState state(model);
    if (actor && model.info().config.actor) set_stream_actor(model, state, *actor);
    std::vector<float> scratch(static_cast<std::size_t>(J) * 9);
    for (int t = std::max(0, first - warm_up); t < end; ++t)
      solve_next_frame(model, state, &s.positions_mm[static_cast<std::size_t>(t) * M * 3], &s.valid[static_cast<std::size_t>(t) * M],
                       t < first ? scratch.data() : &y[static_cast<std::size_t>(t) * J * 9]);
  };
  std::vector<std::thread> workers;
  for (int p = 1; p < pieces; ++p) workers.emplace_back(solve_piece, p);
  solve_piece(0);
  for (auto& w : workers) w.join();
  return y;
}

std::vector<float> solve_take(UsolverModel& model, const motion::MarkerTrajectories& s, Protocol protocol, int batch, int threads,
                              const ActorOffsets* actor) {
  if (const StreamingModel* stream = model.streaming()) return solve_stream(*stream, s, threads, actor);
  const int T = model.frames(), M = s.marker_count(), J = model.info().config.joints, F = s.frame_count;
  std::vector<float> y(static_cast<std::size_t>(F) * J * 9, 0.f);
  if (F == 0) return y;
  // Window starts (may be negative: padded with unobserved frames) and which of its frames to keep.
  std::vector<int> starts;
  if (protocol == Protocol::offline) {
    for (int s0 = 0; s0 < F; s0 += T) starts.push_back(std::min(s0, std::max(0, F - T)));
  } else {
    for (int t = 0; t < F; ++t) starts.push_back(t - T + 1);
  }
  std::vector<float> x(static_cast<std::size_t>(batch) * T * M * 3), out(static_cast<std::size_t>(batch) * T * J * 9);
  std::vector<std::uint8_t> observed(static_cast<std::size_t>(batch) * T * M);
  for (std::size_t first = 0; first < starts.size(); first += static_cast<std::size_t>(batch)) {
    const int n = static_cast<int>(std::min<std::size_t>(batch, starts.size() - first));
    std::fill(x.begin(), x.end(), 0.f);
    std::fill(observed.begin(), observed.end(), 0);
    for (int b = 0; b < n; ++b)
      for (int k = 0; k < T; ++k) {
        const int t = starts[first + b] + k;
        if (t < 0 || t >= F) continue;
        std::memcpy(&x[((static_cast<std::size_t>(b) * T + k) * M) * 3], &s.positions_mm[static_cast<std::size_t>(t) * M * 3], M * 3 * sizeof(float));
        std::memcpy(&observed[(static_cast<std::size_t>(b) * T + k) * M], &s.valid[static_cast<std::size_t>(t) * M], M);
      }
    model.solve(n, x.data(), observed.data(), out.data(), actor);
    for (int b = 0; b < n; ++b) {
      const int start = starts[first + b];
      auto keep = [&](int k) {
        const int t = start + k;
        if (t < 0 || t >= F) return;
        std::memcpy(&y[static_cast<std::size_t>(t) * J * 9], &out[((static_cast<std::size_t>(b) * T + k) * J) * 9], J * 9 * sizeof(float));
      };
      if (protocol == Protocol::live) keep(T - 1);
      else for (int k = 0; k < T; ++k) keep(k);
    }
  }
  return y;
}

}  // namespace usolver::network
