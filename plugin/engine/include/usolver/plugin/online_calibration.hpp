#pragma once
// Calibrates each subject's actor from its own stream while it is solved: a first estimate after
// a few seconds of motion, refined while it runs, until frozen. A new actor is published only when
// it can be a person's (fit::implausibility) and explains the newest frames, which it was not
// calibrated on, better than the current one; Status says why one was refused. The solver's own
// poses of the kept frames guide it where the markers leave the joints free (fit::guide_joints). The bundle adjustment runs on a
// worker thread of its own at a lowered priority (OnlineCalibrationOptions::nice), never on the solve thread, which never waits for it.
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "usolver/fit/actor.hpp"
#include "usolver/fit/calibration_schedule.hpp"
#include "usolver/fit/proportions.hpp"
#include "usolver/plugin/subject_calibration.hpp"
#include "usolver/wire/pose_frame.hpp"

namespace usolver {

/// first_s, every_s: the schedule (fit::CalibrationSchedule, which usolver-eval replays).
struct OnlineCalibrationOptions : fit::CalibrationSchedule {
  double sample_hz = 30;      ///< frames kept per second of stream (the rest only solve)
  int max_frames = 1800;      ///< kept per subject (the oldest goes): memory is bounded
  int picks = 40;             ///< frames each calibration picks for pose variety
  /// The newest kept frames a calibration leaves out (a fifth, 5..60 of them): a new actor is
  /// published only when it explains them at least as well (within 0.1 mm of tracked marker
  /// residual) as the current one, or the template before the first, does.
  bool hold_back = true;
  double freeze_after_s = 0;  ///< > 0: no refinement after this many stream seconds
  /// The worker thread's nice value (0..19): its share of a busy core. The default, 5, was chosen
  /// with scripts/calibration-share.sh and scripts/load-test.sh (docs/stage-network.md): beside
  /// two busy processes it still gives the first actor within about 5 s, where 19 gave none in a
  /// 23-s take, and no solve latency or skipped frame was measured to move between 19 and 0.
  int nice = 5;
  /// The skeletons' proportions (fit::ProportionModel; the engine learns them from the shipped
  /// skeletons): a guided calibration starts from the bones they predict from the limb lengths of
  /// the solver's poses, and the guides are made rigid on those. Unset: the template's bones.
  std::optional<fit::ProportionModel> proportions;
};

class OnlineCalibration {
 public:
  /// `templ`: the template body of `joints` and `layout` (the layout model), its prior.
  OnlineCalibration(fit::KinematicBody templ, std::vector<std::string> joints, std::string skeleton, motion::MarkerLayout layout,
                    OnlineCalibrationOptions options);
  ~OnlineCalibration();  ///< stops the worker; a calibration under way is abandoned
  OnlineCalibration(const OnlineCalibration&) = delete;
  OnlineCalibration& operator=(const OnlineCalibration&) = delete;

  /// The solve thread's frame of `subject` (markers in the layout's slots, mm world) at stream
  /// time t_ns. Keeps a copy sample_hz times a second and wakes the worker when one is due; a
  /// frame that would wait for the worker's lock is not kept (the next one is).
  void offer(const std::string& subject, std::uint64_t t_ns, const float* positions_mm, const std::uint8_t* observed);
  /// The solver's own pose of `subject`'s frame at stream time t_ns (raw: mm, world; a network's,
  /// before the rigid output): it guides the calibration when that frame was kept
  /// (fit::guide_joints_of_poses, on the bones OnlineCalibrationOptions::proportions predicts, or
  /// the template's), and is read only then. Never waits,
  /// as offer; a pose of another size is ignored.
  void guide(const std::string& subject, std::uint64_t t_ns, const PoseFrame& raw);
  /// The actor calibrated for `subject` since the last call, if any (the solve thread; never
  /// waits: while the worker holds its lock, the actor waits for the next call).
  std::optional<fit::Actor> take(const std::string& subject);
  /// `subject` is given this actor: nothing is calibrated for it.
  void give(const std::string& subject);
  /// Stops refining `subject`; false when it is not known.
  bool freeze(const std::string& subject);
  /// Forgets what was kept of `subject` (its source restarted); its actor stays until a new one,
  /// which waits for first_s of the new stream (never a refit on a handful of frames).
  void restart(const std::string& subject);
  /// Forgets `subject` altogether (it went silent and was dropped); a calibration under way for
  /// it is thrown away when it ends. Waits for the lock: the worker holds it only to copy a ring.
  void forget(const std::string& subject);
  SubjectCalibration state(const std::string& subject) const;

 private:
  struct Subject {
    SubjectCalibration status;
    std::vector<float> xyz;            // kept frames, markers * 3 each; once full, a ring
    std::vector<std::uint8_t> seen;
    std::vector<float> poses;          // per kept frame, joints * 9 of the solver's pose; NaN until guided
    std::size_t oldest = 0;            // when full: the frame the next one overwrites
    std::size_t newest = 0;            // the frame kept last
    void forget() { xyz.clear(), seen.clear(), poses.clear(), oldest = newest = 0; }
    std::uint64_t first_ns = 0, last_kept_ns = 0, due_ns = 0;
    bool busy = false;
    bool forgotten = false;            // while busy: drop the result, and the subject unless it came back
    bool restarted = false;            // its source restarted: the next refit waits first_s of new stream
    std::optional<fit::KinematicBody> published;  // the body of the newest actor handed out (none: the template)
    std::optional<fit::Actor> result;
  };
  void work();
  std::size_t pose_floats() const { return static_cast<std::size_t>(template_.joints()) * 9; }  // floats of one guiding pose

  const fit::KinematicBody template_;
  const std::vector<std::string> joints_;
  const std::string skeleton_;
  const motion::MarkerLayout layout_;
  const OnlineCalibrationOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::string, Subject> subjects_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace usolver
