#pragma once
// The calibration guide flags usolver-calibrate and usolver-solve --calibrate share, and the
// guides they make: one calibration in both (docs/calibration.md, "Guided by U-Solver").
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <string>
#include <vector>

#include "usolver/fit/take_calibration.hpp"
#include "usolver/network/shipped_models.hpp"

namespace usolver {

struct GuideFlags {
  bool markers_only = false;
  std::string model;  ///< empty: the shipped streaming model
};

/// --markers-only and --guide MODEL.
inline void add_guide_flags(CLI::App& app, GuideFlags& flags) {
  auto* only = app.add_flag("--markers-only", flags.markers_only, "calibrate from the markers alone, no network guiding where the joints "
                            "are (on takes that are not ranges of motion the markers do not pin them: docs/calibration.md)");
  app.add_option("--guide", flags.model, "the causal U-Solver model whose joints guide the calibration (default: the shipped streaming "
                 "model; runs without LibTorch)")->check(CLI::ExistingFile)->excludes(only);
}

/// What guides calibrate_take on frames [first, first + count) of `slotted` (fit::streamed_take_guides,
/// on the bones the shipped skeletons' proportions predict unless `skeleton_bones_mm` is given);
/// empty with --markers-only.
inline fit::TakeGuides calibration_guides(const GuideFlags& flags, const network::ModelInfo& info, const motion::MarkerLayout& layout,
                                             const motion::MarkerTrajectories& slotted, int first = 0, int count = -1,
                                             const std::vector<motion::Vec3>* skeleton_bones_mm = nullptr) {
  if (flags.markers_only) return {};
  const std::string path = flags.model.empty() ? network::shipped_model(network::kStreamingModel) : flags.model;
  spdlog::info("the joints {} streams guide the calibration (docs/calibration.md)", path);
  const fit::ProportionModel proportions = fit::learn_proportions(fit::load_skeleton_samples(fit::default_skeleton_samples_path()));
  return fit::streamed_take_guides(network::StreamingModel::load(path), info, layout, slotted, first, count, skeleton_bones_mm, &proportions);
}

}  // namespace usolver
