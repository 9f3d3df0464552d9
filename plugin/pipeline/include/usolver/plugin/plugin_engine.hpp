#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "usolver/plugin/engine.hpp"

namespace usolver {

/// Where and how PluginEngine creates its engine (see usolver_options in usolver.h).
struct PluginEngineOptions {
  std::string model_path;         ///< empty = the shipped model
  std::string output_profile = "raw";
  std::string solver = "usolver";  ///< or "ik" or "cluster"
  std::string marker_profile;     ///< the cluster solver's; empty = shipped
  int threads = 1;
  int lookahead_frames = 0;
  int max_subjects = 16;          ///< subjects solved at once; frames of others are refused and counted
  bool online_calibration = true; ///< calibrate each subject's actor from its stream
  double calibration_freeze_s = 0; ///< > 0: stop refining after this many stream seconds
  int calibration_nice = 5;        ///< the calibration thread's nice value, 0..19
  bool refine_with_actor = true;   ///< refine a network's pose onto the frame's markers on the subject's actor
  double subject_timeout_s = 5;   ///< a subject silent this long is dropped, its slot given back; 0 = never
  double max_marker_distance_m = 20; ///< markers farther from the origin are treated as missing; 0 = no limit
  /// (subject, ACTOR.json): those subjects are solved with that actor (set_actor).
  std::vector<std::pair<std::string, std::string>> actors;
};

/// An engine driven through libusolver.so's C ABI, exactly as any host would drive it: this is
/// what usolver-live runs on. Move-only RAII over the opaque handle; throws BadInputError (bad
/// model or profile file) or std::invalid_argument (bad options) from the constructor only.
class PluginEngine final : public Engine {
 public:
  explicit PluginEngine(const PluginEngineOptions& options);
  ~PluginEngine() override;
  PluginEngine(PluginEngine&&) noexcept;
  PluginEngine& operator=(PluginEngine&&) noexcept;

  void push(const MarkerFrame& frame, std::uint64_t receive_time_ns) override;
  bool take_next(PoseFrame& out, std::chrono::milliseconds timeout) override;
  void flush() override;
  SkeletonDefinition skeleton(const std::string& subject) const override;
  EngineCounters counters() const override;
  SubjectCalibration calibration(const std::string& subject) const override;
  bool freeze_calibration(const std::string& subject) override;
  const EngineInfo& info() const override;
  bool failed() const noexcept override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
