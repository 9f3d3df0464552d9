// usolver-train: trains U-Solver on windows synthesised on the fly from the shared motion data.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include <fmt/ranges.h>

#include "usolver/core/data_dir.hpp"
#include "usolver/motion/metrics.hpp"
#include "usolver/network/trainer.hpp"
#include "usolver/network/usolver_model.hpp"
#include "usolver/tools/tool_main.hpp"
#include "usolver/core/shutdown.hpp"

namespace {

using namespace usolver;
using namespace usolver::motion;
using namespace usolver::network;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string output, data = shared_data_dir(), checkpoint, csv, device = "cpu", init_from;
  bool resume = false, fast = false;
  std::int64_t steps = 2000;
  double minutes = 0;
  int batch = 64, threads = 1, data_threads = 1, val_every = 100, val_windows = 128, checkpoint_every = 50;
  NetworkConfig net;
  TrainOptions train;
  double limb_rotation = 0;
  ActorInputConfig actor{kCalibrationMarkerSigmaMm, kCalibrationBoneSigmaMm, 0.2, {}};
};

std::string machine() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
}

struct Validation {
  double mpjpe = 0, mpjre = 0;
};

Validation validate(Trainer& trainer, const WindowGenerator& gen, int windows, int batch) {
  WindowStream stream(gen, batch, 1);
  WindowBatch b;
  std::vector<float> y;
  Validation v;
  int seen = 0;
  for (; seen < windows; seen += batch) {
    stream.next(b);
    trainer.predict(b, y);
    const int per = b.frames * b.joints * 9;
    for (int i = 0; i < b.size; ++i) {
      v.mpjpe += mpjpe_mm(y.data() + i * per, b.y.data() + i * per, b.frames, b.joints);
      v.mpjre += mpjre_deg(y.data() + i * per, b.y.data() + i * per, b.frames, b.joints);
    }
  }
  const int n = seen / batch * batch;
  v.mpjpe /= n, v.mpjre /= n;
  return v;
}

int train(const Options& o, const std::string& command) {
  configure_torch(o.threads);
  const double gflops = measure_matmul_gflops();
  spdlog::info("matrix product: {:.0f} GFLOP/s on {} thread(s)", gflops, o.threads);
  if (gflops < 20)
    spdlog::error("the matrix product is very slow ({:.1f} GFLOP/s): the reference BLAS is loaded; install "
                  "libopenblas0-openmp (scripts/setup.sh does) to train 10x faster", gflops);

  const auto t_load = Clock::now();
  const MotionLibrary lib = MotionLibrary::load(o.data, load_skeleton_profile(default_skeleton_profile_path()),
                                                load_data_split(default_data_split_path()), {Split::train, Split::validation}, 2);
  const MarkerLayout layout = load_marker_layout(default_marker_layout_path());
  WindowConfig wc;
  wc.frames = o.net.frames;
  wc.seed = o.train.seed;
  wc.randomization.limb_rotation_deg = o.limb_rotation;
  if (o.net.actor) {
    wc.actor = o.actor;
    for (const auto& b : lib.reference_take().offsets_mm) wc.actor.template_bones_mm.push_back(b);
  }
  const WindowGenerator train_gen(lib, Split::train, layout, wc);
  WindowConfig vc = wc;
  vc.seed = o.train.seed + 1000;
  vc.shuffle = false;
  vc.stride = o.net.frames;
  vc.corruption = CorruptionConfig{};  // the paper's noise: sigma_o = sigma_s = 0.1, beta = 0.3 m
  vc.actor.template_fraction = 0;      // validated as the stage runs it: on a calibrated actor
  vc.randomization.limb_rotation_deg = 0;  // and on the motion as captured
  const WindowGenerator val_gen(lib, Split::validation, layout, vc);
  spdlog::info("data: {} train windows, {} validation windows, loaded in {:.1f} s", train_gen.size(), val_gen.size(),
               std::chrono::duration<double>(Clock::now() - t_load).count());

  const ModelInfo info = training_model_info(lib, layout, o.net);

  TrainOptions to = o.train;
  to.epoch_windows = static_cast<std::int64_t>(train_gen.size());
  to.device = o.device;
  if (o.fast && o.device == "cpu") {
    to.replicas = o.threads;
    to.fused_attention = true;
    spdlog::info("fast path: fused attention, the batch split between {} replicas of one thread each", o.threads);
  }
  Trainer trainer(info, to);
  if (o.resume && !o.checkpoint.empty() && std::filesystem::exists(o.checkpoint + "/state.json")) {
    trainer.load_checkpoint(o.checkpoint);
    spdlog::info("resumed from {} at step {}", o.checkpoint, trainer.steps());
  } else if (!o.init_from.empty()) {
    const auto fresh = trainer.initialise_from(o.init_from);
    spdlog::info("initialised from {}; {} tensors start fresh: {}", o.init_from, fresh.size(), fmt::join(fresh, ", "));
  }
  spdlog::info("network: {} parameters, config {}", trainer.parameter_count(), info.config.to_json());

  std::ofstream csv;
  if (!o.csv.empty()) {
    const bool fresh = !(o.resume && std::filesystem::exists(o.csv));
    csv.open(o.csv, fresh ? std::ios::trunc : std::ios::app);
    if (!csv) throw BadInputError(o.csv + ": cannot write the curve file");
    if (fresh) csv << "step,windows,epoch,lr,loss,l1,l_acc,val_mpjpe_mm,val_mpjre_deg,elapsed_s\n";
  }
  WindowStream stream(train_gen, o.batch, o.data_threads, static_cast<std::uint64_t>(trainer.steps()) * o.batch);
  WindowBatch batch;
  const auto t0 = Clock::now();
  const std::int64_t first_step = trainer.steps();
  double running = 0;
  Validation last;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto train_seconds = [&] { return trainer.checkpoint_train_seconds() + elapsed(); };  // every run so far
  auto finish_model = [&] {
    ModelInfo out = info;
    out.training = nlohmann::json{{"command", command}, {"seed", o.train.seed}, {"steps", trainer.steps()},
                                  {"windows", trainer.windows_seen()}, {"batch", o.batch}, {"fast", o.fast},
                                  {"epoch_windows", to.epoch_windows}, {"train_seconds_this_run", elapsed()}, {"train_seconds", train_seconds()},
                                  {"machine", machine()}, {"data", "../shared/data/motion, splits.json train"},
                                  {"val_mpjpe_mm", last.mpjpe}, {"val_mpjre_deg", last.mpjre}}.dump();
    trainer.save_model(o.output, out);
    if (!o.checkpoint.empty()) trainer.save_checkpoint(o.checkpoint, train_seconds());
  };
  while (trainer.steps() < o.steps && !stop_requested()) {
    if (o.minutes > 0 && elapsed() > o.minutes * 60) {
      spdlog::info("time limit of {} min reached", o.minutes);
      break;
    }
    stream.next(batch);
    const StepLoss l = trainer.step(batch);
    running = trainer.steps() - first_step == 1 ? l.total : 0.95 * running + 0.05 * l.total;
    const std::int64_t s = trainer.steps();
    const bool val = s % o.val_every == 0 || s == o.steps;
    if (val) last = validate(trainer, val_gen, o.val_windows, std::min(o.batch, o.val_windows));
    const double rate = (s - first_step) / elapsed();
    const double eta = (o.steps - s) / std::max(rate, 1e-9);
    std::fprintf(stderr, "\r[%6lld/%lld] %5.1f%%  loss %.4f (running %.4f)  lr %.2e  %.2f steps/s  ETA %dh%02dm  val MPJPE %.1f mm MPJRE %.1f deg   ",
                 static_cast<long long>(s), static_cast<long long>(o.steps), 100.0 * s / o.steps, l.total, running,
                 trainer.learning_rate(), rate, static_cast<int>(eta / 3600), static_cast<int>(eta / 60) % 60, last.mpjpe, last.mpjre);
    if (csv)
      csv << s << "," << trainer.windows_seen() << "," << static_cast<double>(trainer.windows_seen()) / to.epoch_windows << ","
          << trainer.learning_rate() << "," << l.total << "," << l.l1 << "," << l.acc << ","
          << (val ? std::to_string(last.mpjpe) : "") << "," << (val ? std::to_string(last.mpjre) : "") << "," << train_seconds() << "\n"
          << std::flush;
    if (val || s % o.checkpoint_every == 0) finish_model();
  }
  std::fprintf(stderr, "\n");
  if (trainer.steps() > first_step) {
    last = validate(trainer, val_gen, o.val_windows, std::min(o.batch, o.val_windows));
    finish_model();
  }
  spdlog::info("stopped at step {} after {:.0f} s; validation MPJPE {:.1f} mm, MPJRE {:.1f} deg; wrote {}", trainer.steps(),
               elapsed(), last.mpjpe, last.mpjre, o.output);
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Trains U-Solver on windows synthesised on the fly from ../shared/data/motion.", "usolver-train"};
  Options o;
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(i ? argv[i] : "usolver-train");
  app.add_option("-o,--output", o.output, "model file to write (safetensors)")->required();
  app.add_option("--data", o.data, kSharedDataHelp)->check(CLI::ExistingDirectory);
  app.add_option("--checkpoint", o.checkpoint, "checkpoint folder (written every --checkpoint-every steps)");
  app.add_flag("--resume", o.resume, "continue from --checkpoint when it holds one");
  app.add_option("--steps", o.steps, "total optimiser steps")->check(CLI::PositiveNumber);
  app.add_option("--minutes", o.minutes, "stop (and save) after this long, whatever --steps says");
  app.add_option("--batch", o.batch, "windows per step")->check(CLI::Range(1, 4096));
  app.add_option("--frames", o.net.frames, "window length T")->check(CLI::Range(3, 1024));
  app.add_option("--architecture", o.net.architecture, "usolver, or resnet: Holden 2018's per-frame baseline (--d-model wide, --blocks residual blocks)")
      ->check(CLI::IsMember(NetworkConfig::architectures()))->capture_default_str();
  app.add_option("--ablation", o.net.ablation, "one of the paper's Table 5 ablations (docs/baselines.md)")
      ->check(CLI::IsMember(NetworkConfig::ablations()));
  app.add_option("--d-model", o.net.d_model, "token width (resnet: layer width)")->check(CLI::Range(4, 4096));
  app.add_option("--heads", o.net.heads, "attention heads")->check(CLI::Range(1, 64));
  app.add_option("--stages", o.net.stages, "U-Net stages L")->check(CLI::Range(1, 8));
  app.add_option("--blocks", o.net.blocks, "DeST blocks per stage (resnet: residual blocks)")->check(CLI::Range(1, 8));
  app.add_flag("--causal", o.net.causal, "the streaming variant: causal temporal attention and MAN, per-frame centring");
  app.add_option("--lookback", o.net.lookback, "causal: frames a temporal attention sees")->check(CLI::Range(1, 1000));
  app.add_option("--man-kernel", o.net.man_kernel, "causal: frames the MAN sees")->check(CLI::Range(1, 1000));
  app.add_flag("--actor", o.net.actor, "conditioned on the calibrated actor (docs/network.md \"The actor input\")");
  app.add_option("--actor-marker-sigma", o.actor.marker_sigma_mm, "--actor: per-axis error of the marker offsets told, mm (a calibration's)");
  app.add_option("--actor-bone-sigma", o.actor.bone_sigma_mm, "--actor: per-axis error of the bone offsets told, mm");
  app.add_option("--actor-template-fraction", o.actor.template_fraction, "--actor: windows told the template actor instead")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--limb-rotation", o.limb_rotation, "pose augmentation: each window's shoulders turned by up to DEG degrees, "
                 "hips by half (0: off)")->check(CLI::Range(0.0, 180.0));
  app.add_option("--init-from", o.init_from, "start from the tensors of this model file that fit (name and shape)")
      ->check(CLI::ExistingFile);
  app.add_option("--lr", o.train.learning_rate, "Adam learning rate");
  app.add_option("--lr-decay", o.train.lr_decay, "learning-rate factor every --decay-epochs");
  app.add_option("--decay-epochs", o.train.decay_every_epochs, "epochs between decays (epoch = the train catalogue, in windows)");
  app.add_option("--acc-weight", o.train.acc_weight, "weight of the acceleration loss");
  app.add_option("--seed", o.train.seed, "seed of the weights and of the data");
  app.add_option("--threads", o.threads, "LibTorch intra-op threads (with --fast: replicas of one thread each)")->check(CLI::Range(1, 256));
  app.add_flag("--fast", o.fast, "CPU: the fast trainer (fused attention, the batch split between --threads replicas; the same loss "
               "and gradients, docs/network.md)");
  app.add_option("--data-threads", o.data_threads, "window-synthesis threads")->check(CLI::Range(1, 64));
  app.add_option("--val-every", o.val_every, "steps between validations")->check(CLI::PositiveNumber);
  app.add_option("--val-windows", o.val_windows, "validation windows (validation split, paper noise)")->check(CLI::PositiveNumber);
  app.add_option("--checkpoint-every", o.checkpoint_every, "steps between checkpoints")->check(CLI::PositiveNumber);
  app.add_option("--csv", o.csv, "write the training curves here");
  app.add_option("--device", o.device, "cpu or cuda");
  return tool_main(app, argc, argv, [&] { return train(o, command); });
}
