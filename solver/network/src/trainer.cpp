#include "usolver/network/trainer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "model_io.hpp"
#include "usolver/network/actor_input.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::network {

struct Trainer::Impl {
  ModelInfo info;
  TrainOptions options;
  torch::Device device{torch::kCPU};
  UsolverNet net{nullptr};
  std::vector<UsolverNet> copies;  // replicas 1.. (replica 0 is `net`), their parameters aliasing net's
  std::unique_ptr<torch::optim::Adam> adam;
  std::int64_t steps = 0, windows = 0;
  double checkpoint_seconds = 0;  // training time before this run, from the checkpoint

  double lr() const {
    const double period = static_cast<double>(options.epoch_windows) * options.decay_every_epochs;
    return options.learning_rate * std::pow(options.lr_decay, std::floor(static_cast<double>(windows) / std::max(1.0, period)));
  }
  // Network input and target for windows [first, first + count) of a batch.
  struct Tensors {
    Centred in;
    torch::Tensor target, actor_markers, actor_bones;  // actor_*: actor models only
    torch::Tensor forward(UsolverNet& net) const { return net->forward(in.input, in.anchor_step, actor_markers, actor_bones); }
  };
  Tensors tensors(const motion::WindowBatch& b, int first = 0, int count = -1) const {
    if (count < 0) count = b.size;
    const std::int64_t T = b.frames, M = b.markers, J = b.joints;
    const auto x = torch::from_blob(const_cast<float*>(b.x.data()) + first * T * M * 3, {count, T, M, 3}, torch::kFloat);
    const auto obs = torch::from_blob(const_cast<std::uint8_t*>(b.observed.data()) + first * T * M, {count, T, M}, torch::kUInt8);
    Tensors t;
    t.in = centre_input(info.config, x, obs);
    for (auto* v : {&t.in.input, &t.in.centre, &t.in.anchor_step})
      if (v->defined()) *v = v->to(device);
    const auto y = torch::from_blob(const_cast<float*>(b.y.data()) + first * T * J * 9, {count, T, J, 9}, torch::kFloat).to(device);
    t.target = to_centred(y, t.in.centre);
    if (info.config.actor) {
      if (b.actor_marker_mm.size() != static_cast<std::size_t>(b.size * M * 3) || b.actor_bone_mm.size() != static_cast<std::size_t>(b.size * J * 3))
        throw BadInputError("an actor model's batch needs the actor told (WindowConfig::actor)");
      t.actor_markers = torch::empty({count, M, 3});
      t.actor_bones = torch::empty({count, J, 3});
      for (int w = 0; w < count; ++w) {
        const auto at = [](const std::vector<float>& v, std::size_t from, std::size_t n) {
          return std::vector<float>(v.begin() + static_cast<std::ptrdiff_t>(from), v.begin() + static_cast<std::ptrdiff_t>(from + n));
        };
        const ActorOffsets actor{at(b.actor_marker_mm, (first + w) * M * 3, M * 3), at(b.actor_bone_mm, (first + w) * J * 3, J * 3)};
        actor_features(info, actor, t.actor_markers.data_ptr<float>() + w * M * 3, t.actor_bones.data_ptr<float>() + w * J * 3);
      }
      t.actor_markers = t.actor_markers.to(device);
      t.actor_bones = t.actor_bones.to(device);
    }
    return t;
  }

  // Loss of windows [first, first + count) of a batch through `copy`, weighed by its share of
  // the batch, and its gradients in `copy`'s parameters.
  StepLoss slice_backward(UsolverNet& copy, const motion::WindowBatch& batch, int first, int count) const {
    copy->train();
    const Tensors t = tensors(batch, first, count);
    const Loss loss = usolver_loss(t.forward(copy), t.target, options.acc_weight);
    const double share = static_cast<double>(count) / batch.size;
    (loss.total * share).backward();
    return {loss.total.item<double>() * share, loss.l1.item<double>() * share, loss.acc.item<double>() * share};
  }

  // Loss and gradients (in the parameters' .grad) of the whole batch. With replicas, each copy
  // takes a slice on its own thread, one LibTorch thread each, so the summed gradients are the
  // whole batch's mean loss's.
  StepLoss backward(const motion::WindowBatch& batch) {
    adam->zero_grad();
    const int R = std::min<int>(1 + static_cast<int>(copies.size()), batch.size);
    if (R == 1) return slice_backward(net, batch, 0, batch.size);
    std::vector<StepLoss> parts(static_cast<std::size_t>(R));
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(R));
    std::vector<std::thread> threads;
    for (int r = 0; r < R; ++r) {
      UsolverNet& copy = r == 0 ? net : copies[static_cast<std::size_t>(r - 1)];
      if (r > 0) alias(copy);
      const int first = batch.size * r / R, count = batch.size * (r + 1) / R - first;
      threads.emplace_back([&, r, first, count] {
        try {
          // One LibTorch thread here: the copies, not the intra-op pool, use the cores. (OpenMP's
          // count is per thread; the callers' threads keep theirs.)
          at::set_num_threads(1);
          parts[static_cast<std::size_t>(r)] = slice_backward(copy, batch, first, count);
        } catch (...) {
          errors[static_cast<std::size_t>(r)] = std::current_exception();
        }
      });
    }
    for (auto& t : threads) t.join();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
    torch::NoGradGuard no_grad;
    const auto params = net->parameters();
    for (int r = 1; r < R; ++r) {
      const auto other = copies[static_cast<std::size_t>(r - 1)]->parameters();
      for (std::size_t k = 0; k < params.size(); ++k) {
        auto& g = params[k].mutable_grad();
        const auto& h = other[k].grad();
        if (!h.defined()) continue;
        if (g.defined()) g.add_(h);
        else g = h.clone();
      }
      copies[static_cast<std::size_t>(r - 1)]->zero_grad();
    }
    StepLoss total;
    for (const auto& p : parts) total.total += p.total, total.l1 += p.l1, total.acc += p.acc;
    return total;
  }

  // A copy's parameters share the master's storage (Adam's in-place updates reach every copy);
  // only their gradients are their own. Done each step: a loaded checkpoint replaces storage.
  void alias(UsolverNet& copy) const {
    const auto mine = net->parameters(), theirs = copy->parameters();
    for (std::size_t k = 0; k < mine.size(); ++k)
      if (theirs[k].data_ptr() != mine[k].data_ptr()) theirs[k].set_data(mine[k]);
  }
};

ModelInfo training_model_info(const motion::MotionLibrary& lib, const motion::MarkerLayout& layout, NetworkConfig config) {
  ModelInfo info;
  info.config = std::move(config);
  info.config.markers = layout.size();
  info.config.joints = lib.profile.size();
  info.markers = layout.names();
  info.joints = lib.profile.joints;
  info.parents = lib.profile.parents;
  info.skeleton_profile = lib.profile.name;
  info.layout = layout.name;
  for (const auto& off : lib.reference_take().offsets_mm)
    for (int k = 0; k < 3; ++k) info.rest_offsets_mm.push_back(static_cast<float>(off[k]));
  if (info.config.actor) {
    const motion::BoundLayout bound = motion::bind_layout(layout, lib.profile.joints);
    for (const auto& o : bound.offset_mm)
      for (int k = 0; k < 3; ++k) info.actor_marker_offsets_mm.push_back(static_cast<float>(o[k]));
  }
  return info;
}

Trainer::Trainer(const ModelInfo& info, const TrainOptions& options) : impl_(std::make_unique<Impl>()) {
  info.config.validate();
  impl_->info = info;
  impl_->options = options;
  if (options.device == "cuda") {
    if (!torch::cuda::is_available()) throw BadInputError("--device cuda: this LibTorch sees no CUDA device");
    impl_->device = torch::Device(torch::kCUDA);
  } else if (options.device != "cpu") {
    throw BadInputError("expected --device cpu or cuda, got '" + options.device + "'");
  }
  torch::manual_seed(options.seed);
  impl_->net = UsolverNet(info.config);
  impl_->net->to(impl_->device);
  impl_->adam = std::make_unique<torch::optim::Adam>(impl_->net->parameters(), torch::optim::AdamOptions(options.learning_rate));
  if (options.replicas < 1 || options.replicas > 64) throw BadInputError("expected 1..64 replicas, got " + std::to_string(options.replicas));
  if (impl_->device == torch::kCPU)
    for (int r = 1; r < options.replicas; ++r) {
      impl_->copies.emplace_back(info.config);
      impl_->alias(impl_->copies.back());
    }
  if (impl_->device == torch::kCPU && options.fused_attention) {
    impl_->net->use_fused_attention(true);
    for (auto& c : impl_->copies) c->use_fused_attention(true);
  }
}

Trainer::Trainer(Trainer&&) noexcept = default;
Trainer& Trainer::operator=(Trainer&&) noexcept = default;
Trainer::~Trainer() = default;

StepLoss Trainer::step(const motion::WindowBatch& batch) {
  auto& m = *impl_;
  for (auto& group : m.adam->param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(m.lr());
  const StepLoss loss = m.backward(batch);
  m.adam->step();
  ++m.steps;
  m.windows += batch.size;
  return loss;
}

StepLoss Trainer::gradient(const motion::WindowBatch& batch, std::vector<float>& gradient) {
  const StepLoss loss = impl_->backward(batch);
  gradient.clear();
  for (const auto& p : impl_->net->parameters()) {
    if (!p.grad().defined()) {
      gradient.insert(gradient.end(), static_cast<std::size_t>(p.numel()), 0.0f);
      continue;
    }
    const auto g = p.grad().to(torch::kCPU).contiguous();
    gradient.insert(gradient.end(), g.data_ptr<float>(), g.data_ptr<float>() + g.numel());
  }
  return loss;
}

void Trainer::predict(const motion::WindowBatch& batch, std::vector<float>& y) {
  auto& m = *impl_;
  torch::NoGradGuard no_grad;
  m.net->eval();
  const Impl::Tensors t = m.tensors(batch);
  const auto out = from_centred(t.forward(m.net), t.in.centre).to(torch::kCPU).contiguous();
  y.assign(out.data_ptr<float>(), out.data_ptr<float>() + out.numel());
}

double Trainer::learning_rate() const { return impl_->lr(); }
std::int64_t Trainer::steps() const { return impl_->steps; }
std::int64_t Trainer::windows_seen() const { return impl_->windows; }

std::int64_t Trainer::parameter_count() const {
  std::int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

std::vector<double> Trainer::alphas() const {
  std::vector<double> out;
  for (const auto& a : impl_->net->alphas()) out.push_back(a.item<double>());
  return out;
}

std::vector<std::string> Trainer::parameters_without_gradient() const {
  std::vector<std::string> out;
  for (const auto& p : impl_->net->named_parameters())
    if (!p.value().grad().defined() || p.value().grad().abs().max().item<double>() == 0.0) out.push_back(p.key());
  return out;
}

std::vector<std::string> Trainer::initialise_from(const std::string& path) {
  auto& m = *impl_;
  const TensorFile file = read_safetensors(path);
  torch::NoGradGuard no_grad;
  std::vector<std::string> fresh;
  for (auto& p : m.net->named_parameters()) {
    const auto it = file.tensors.find(p.key());
    if (it == file.tensors.end() || it->second.shape != p.value().sizes().vec()) {
      fresh.push_back(p.key());
      continue;
    }
    p.value().copy_(torch::from_blob(const_cast<float*>(it->second.values.data()), p.value().sizes(), torch::kFloat).to(m.device));
  }
  if (fresh.size() == m.net->named_parameters().size())
    throw BadInputError(path + ": no tensor of this file fits the network (another architecture or not a usolver model)");
  return fresh;
}

void Trainer::save_model(const std::string& path, const ModelInfo& info) const {
  UsolverNet cpu = impl_->net;
  if (impl_->device != torch::kCPU) {
    cpu = UsolverNet(impl_->info.config);
    load_weights(path, weights_of(impl_->net), cpu);
  }
  network::save_model(path, cpu, info);
}

void Trainer::save_checkpoint(const std::string& dir, double train_seconds) const {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  save_model(dir + "/model.safetensors", impl_->info);
  torch::save(*impl_->adam, dir + "/optimizer.pt.tmp");
  fs::rename(dir + "/optimizer.pt.tmp", dir + "/optimizer.pt");
  {
    std::ofstream out(dir + "/state.json.tmp");
    out << nlohmann::json{{"steps", impl_->steps}, {"windows", impl_->windows}, {"train_seconds", train_seconds},
                          {"config", impl_->info.config.to_json()}}.dump(1);
  }
  fs::rename(dir + "/state.json.tmp", dir + "/state.json");
}

double Trainer::checkpoint_train_seconds() const { return impl_->checkpoint_seconds; }

void Trainer::load_checkpoint(const std::string& dir) {
  auto& m = *impl_;
  std::ifstream in(dir + "/state.json");
  if (!in) throw BadInputError(dir + ": no checkpoint here (state.json missing)");
  try {
    const auto state = nlohmann::json::parse(in);
    if (state.at("config").get<std::string>() != m.info.config.to_json())
      throw BadInputError(dir + ": the checkpoint has network config " + state.at("config").get<std::string>() +
                          ", this run asks for " + m.info.config.to_json());
    ModelInfo info;
    UsolverNet loaded = load_model(dir + "/model.safetensors", info);
    load_weights(dir + "/model.safetensors", weights_of(loaded), m.net);
    torch::load(*m.adam, dir + "/optimizer.pt", m.device);
    m.steps = state.at("steps").get<std::int64_t>();
    m.windows = state.at("windows").get<std::int64_t>();
    m.checkpoint_seconds = state.value("train_seconds", 0.0);
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(dir + "/state.json: " + e.what());
  } catch (const c10::Error& e) {
    throw BadInputError(dir + "/optimizer.pt: " + e.what_without_backtrace());
  }
}

}  // namespace usolver::network
