#include "usolver/network/trainer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "model_io.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::network {

struct Trainer::Impl {
  ModelInfo info;
  TrainOptions options;
  torch::Device device{torch::kCPU};
  UsolverNet net{nullptr};
  std::unique_ptr<torch::optim::Adam> adam;
  std::int64_t steps = 0, windows = 0;
  double checkpoint_seconds = 0;  // training time before this run, from the checkpoint

  double lr() const {
    const double period = static_cast<double>(options.epoch_windows) * options.decay_every_epochs;
    return options.learning_rate * std::pow(options.lr_decay, std::floor(static_cast<double>(windows) / std::max(1.0, period)));
  }
  // Centred network input and target for a batch.
  std::pair<Centred, torch::Tensor> tensors(const motion::WindowBatch& b) const {
    const auto x = torch::from_blob(const_cast<float*>(b.x.data()), {b.size, b.frames, b.markers, 3}, torch::kFloat);
    const auto obs = torch::from_blob(const_cast<std::uint8_t*>(b.observed.data()), {b.size, b.frames, b.markers}, torch::kUInt8);
    Centred c = centre_input(info.config, x, obs);
    for (auto* t : {&c.input, &c.centre, &c.anchor_step})
      if (t->defined()) *t = t->to(device);
    const auto y = torch::from_blob(const_cast<float*>(b.y.data()), {b.size, b.frames, b.joints, 9}, torch::kFloat).to(device);
    return {c, to_centred(y, c.centre)};
  }
};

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
}

Trainer::Trainer(Trainer&&) noexcept = default;
Trainer& Trainer::operator=(Trainer&&) noexcept = default;
Trainer::~Trainer() = default;

StepLoss Trainer::step(const motion::WindowBatch& batch) {
  auto& m = *impl_;
  for (auto& group : m.adam->param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(m.lr());
  m.net->train();
  const auto [in, target] = m.tensors(batch);
  m.adam->zero_grad();
  const Loss loss = usolver_loss(m.net->forward(in.input, in.anchor_step), target, m.options.acc_weight);
  loss.total.backward();
  m.adam->step();
  ++m.steps;
  m.windows += batch.size;
  return {loss.total.item<double>(), loss.l1.item<double>(), loss.acc.item<double>()};
}

void Trainer::predict(const motion::WindowBatch& batch, std::vector<float>& y) {
  auto& m = *impl_;
  torch::NoGradGuard no_grad;
  m.net->eval();
  const auto [in, target] = m.tensors(batch);
  const auto out = from_centred(m.net->forward(in.input, in.anchor_step), in.centre).to(torch::kCPU).contiguous();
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
