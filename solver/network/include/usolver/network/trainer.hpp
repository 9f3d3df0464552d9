#pragma once
// One U-Solver training run's state: the network, Adam, the learning-rate schedule, checkpoints.
// LibTorch stays behind this header.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/motion_library.hpp"
#include "usolver/motion/window_stream.hpp"
#include "usolver/network/model_info.hpp"

namespace usolver::network {

struct TrainOptions {
  double learning_rate = 1e-3;
  double lr_decay = 0.9;           ///< multiplied in every decay_every_epochs epochs
  int decay_every_epochs = 5;
  std::int64_t epoch_windows = 1;  ///< windows per epoch (on-the-fly data: the catalogue size)
  double acc_weight = 0.05;        ///< L = (1 - w) L1(Y) + w L1(Y'')
  std::string device = "cpu";      ///< "cpu" or "cuda"
  std::uint64_t seed = 1;          ///< weight initialisation
  /// The fast path on CPU (docs/network.md, "Training throughput"): the batch is split between
  /// this many copies of the network, each on its own thread with one LibTorch thread, their
  /// gradients summed into one Adam step. 1 (or cuda): today's single graph on the intra-op pool.
  /// The loss and gradients are those of the whole batch either way (TrainerReplicas test).
  int replicas = 1;
  /// The fast path's attention: one autograd function with a hand-written backward (same values).
  bool fused_attention = false;
};

struct StepLoss {
  double total = 0, l1 = 0, acc = 0;
};

/// What a model trained on `lib` with `layout` records: `config` with the layout's markers and the
/// profile's joints, the names, the hierarchy and the rest offsets of subject 01 (mm).
ModelInfo training_model_info(const motion::MotionLibrary& lib, const motion::MarkerLayout& layout, NetworkConfig config);

class Trainer {
 public:
  /// Throws BadInputError for an unavailable device or an invalid configuration.
  Trainer(const ModelInfo& info, const TrainOptions& options);
  Trainer(Trainer&&) noexcept;
  Trainer& operator=(Trainer&&) noexcept;
  ~Trainer();

  /// One Adam step on a batch (positions in world mm, as the window generator makes them).
  StepLoss step(const motion::WindowBatch& batch);
  /// The loss of a batch and its gradient, flattened parameter by parameter, without a step
  /// (for the parity of the fast path with the reference).
  StepLoss gradient(const motion::WindowBatch& batch, std::vector<float>& gradient);
  /// Predictions for a batch, in the generator's Y layout (world mm), without gradients.
  void predict(const motion::WindowBatch& batch, std::vector<float>& y);

  double learning_rate() const;
  std::int64_t steps() const;
  std::int64_t windows_seen() const;
  std::int64_t parameter_count() const;
  std::vector<double> alphas() const;          ///< every DeST block's mixing weight
  std::vector<std::string> parameters_without_gradient() const;  ///< after the last step

  /// Warm start: copies every tensor of the model file whose name and shape this network shares
  /// (a window model's weights into its causal variant) and returns the names left at their
  /// initialisation. Throws BadInputError for an unreadable file or one that shares nothing.
  std::vector<std::string> initialise_from(const std::string& path);

  void save_model(const std::string& path, const ModelInfo& info) const;
  /// dir/model.safetensors, dir/optimizer.pt, dir/state.json; each written then renamed.
  /// `train_seconds`: wall time spent training so far, every run included, in s.
  void save_checkpoint(const std::string& dir, double train_seconds) const;
  /// Throws BadInputError when the checkpoint is missing, partial or of another architecture.
  void load_checkpoint(const std::string& dir);
  /// The training time the loaded checkpoint recorded, in s (0: a fresh run, or a checkpoint
  /// written before checkpoints recorded it).
  double checkpoint_train_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver::network
