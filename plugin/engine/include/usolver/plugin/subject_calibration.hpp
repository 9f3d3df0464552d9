#pragma once
// Where one subject's actor calibration stands, as Status and usolver-listen show it.
#include <cstdint>
#include <string>
#include <utility>

namespace usolver {

struct SubjectCalibration {
  enum class State : std::uint8_t {
    none,        ///< not calibrated (online calibration off, or nothing seen yet)
    collecting,  ///< keeping frames for the first estimate
    calibrated,  ///< solved with an actor calibrated from the stream; still refined
    frozen,      ///< calibrated, no longer refined
    given,       ///< an actor file was given for it
    rejected,    ///< no plausible actor from its stream yet (`reason` says why); solved without one
  };
  std::string subject;
  State state = State::none;
  std::uint32_t updates = 0;  ///< actors calibrated from the stream so far
  float rms_mm = 0;           ///< marker residual of the newest one over its frames
  float seconds = 0;          ///< of stream the newest one was calibrated on
  std::string reason;         ///< why the last calibration was refused ("" = it was not)

  /// Nothing known of `subject` yet.
  static SubjectCalibration of(std::string subject) {
    SubjectCalibration c;
    c.subject = std::move(subject);
    return c;
  }
};

inline const char* to_string(SubjectCalibration::State s) {
  switch (s) {
    case SubjectCalibration::State::collecting: return "collecting";
    case SubjectCalibration::State::calibrated: return "calibrated";
    case SubjectCalibration::State::frozen: return "frozen";
    case SubjectCalibration::State::given: return "given";
    case SubjectCalibration::State::rejected: return "rejected";
    default: return "none";
  }
}

}  // namespace usolver
