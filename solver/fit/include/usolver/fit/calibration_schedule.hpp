#pragma once
// When a live stream's actor is calibrated: usolver-live's online calibration runs it, and
// usolver-eval's live protocol replays the same schedule offline.

namespace usolver::fit {

struct CalibrationSchedule {
  double first_s = 3;   ///< stream seconds before the first estimate
  double every_s = 10;  ///< then a refinement this often, on everything kept so far
};

}  // namespace usolver::fit
