#include "usolver/network/usolver_model.hpp"

#include <malloc.h>

#include <chrono>

#include "model_io.hpp"

namespace usolver::network {

struct UsolverModel::Impl {
  ModelInfo info;
  UsolverNet net{nullptr};
  std::unique_ptr<StreamingModel> stream;  // causal models
};

UsolverModel::UsolverModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UsolverModel::UsolverModel(UsolverModel&&) noexcept = default;
UsolverModel& UsolverModel::operator=(UsolverModel&&) noexcept = default;
UsolverModel::~UsolverModel() = default;

UsolverModel UsolverModel::load(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->net = load_model(path, impl->info);
  if (impl->info.config.causal) impl->stream = std::make_unique<StreamingModel>(StreamingModel::load(path));
  return UsolverModel(std::move(impl));
}

const ModelInfo& UsolverModel::info() const { return impl_->info; }
const StreamingModel* UsolverModel::streaming() const { return impl_->stream.get(); }

std::int64_t UsolverModel::parameter_count() const {
  std::int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

void UsolverModel::solve(int batch, const float* x, const std::uint8_t* observed, float* y, const ActorOffsets* actor) {
  const auto& c = impl_->info.config;
  c10::InferenceMode inference;  // no autograd bookkeeping at all, cheaper than NoGradGuard
  const auto xs = torch::from_blob(const_cast<float*>(x), {batch, c.frames, c.markers, 3}, torch::kFloat);
  const auto obs = torch::from_blob(const_cast<std::uint8_t*>(observed), {batch, c.frames, c.markers}, torch::kUInt8);
  const Centred in = centre_input(c, xs, obs);
  torch::Tensor actor_markers, actor_bones;  // undefined: the template actor
  if (c.actor && actor) {
    actor_markers = torch::empty({1, c.markers, 3});
    actor_bones = torch::empty({1, c.joints, 3});
    actor_features(impl_->info, *actor, actor_markers.data_ptr<float>(), actor_bones.data_ptr<float>());
    actor_markers = actor_markers.expand({batch, c.markers, 3});
    actor_bones = actor_bones.expand({batch, c.joints, 3});
  }
  const auto out = from_centred(impl_->net->forward(in.input, in.anchor_step, actor_markers, actor_bones), in.centre).contiguous();
  std::copy(out.data_ptr<float>(), out.data_ptr<float>() + out.numel(), y);
}

void configure_torch(int threads) {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  torch::set_num_threads(std::max(1, threads));
}

double measure_matmul_gflops() {
  torch::NoGradGuard no_grad;
  const auto a = torch::randn({512, 512}), b = torch::randn({512, 512});
  auto c = torch::mm(a, b);  // warm-up
  const int reps = 10;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) c = torch::mm(a, b);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return 2.0 * 512 * 512 * 512 * reps / s / 1e9;
}

}  // namespace usolver::network
