#pragma once
// From NatNet frames to usolver's MarkerFrames: a Motive marker set is a subject, its markers keep
// the names the model definition gives them, occluded markers are missing, and positions move from
// Motive's frame (metres, Y up or Z up, right-handed) to usolver's world frame W (mm, Z up).
#include <cstdint>
#include <vector>

#include "usolver/capture/natnet_message.hpp"
#include "usolver/wire/marker_frame.hpp"

namespace usolver {

/// Motive's up axis (its streaming setting; Y by default).
enum class NatNetUp : std::uint8_t { y, z };

/// p_WM in mm from a Motive position in metres: Y up is turned +90 degrees about X
/// ((x, y, z) -> (1000 x, -1000 z, 1000 y)), Z up only scaled.
Vec3f natnet_to_world_mm(const NatNetPoint& p, NatNetUp up) noexcept;
/// The inverse: what Motive would send for p_WM (mm).
NatNetPoint world_mm_to_natnet(const Vec3f& p_mm, NatNetUp up) noexcept;

/// Motive's packed SMPTE timecode (hours, minutes, seconds, frames in the bytes from high to low),
/// or nullopt when the frame carries none (0).
std::optional<Timecode> natnet_timecode(std::uint32_t timecode, std::uint32_t subframe, float rate_hz) noexcept;

/// The subjects of one model definition.
class NatNetSubjects {
 public:
  NatNetSubjects() = default;
  explicit NatNetSubjects(const NatNetModelDef& model);

  /// The marker sets that become subjects (Motive's aggregate "all" is not one).
  std::size_t subject_count() const noexcept { return subjects_.size(); }

  /// One MarkerFrame per subject the frame carries (its marker set data, or labeled markers of its
  /// rigid body or skeleton), appended to `out`. A marker is missing when it is occluded, not among
  /// the labeled markers of its asset, zero or not finite. capture_time_ns and the rate are the
  /// caller's (the frame has neither).
  void to_marker_frames(const NatNetFrame& frame, NatNetUp up, std::uint64_t capture_time_ns, float rate_hz,
                        std::vector<MarkerFrame>& out) const;

 private:
  struct Subject {
    std::string name;
    std::vector<std::string> markers;
    std::int32_t asset_id = -1;  ///< the rigid body or skeleton of the same name; -1 = none
  };
  std::vector<Subject> subjects_;
};

}  // namespace usolver
