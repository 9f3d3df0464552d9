#pragma once
// The paper's accuracy metrics over joint sequences in the window layout Y (frames * joints * 9:
// 6D rotation of R_WJ, then p_WJ in mm). Predicted 6D values are orthonormalised (Gram-Schmidt).
#include "usolver/motion/marker_layout.hpp"

namespace usolver::motion {

/// Mean per-joint position error, mm: mean over frames and joints of |p_pred - p_true|.
double mpjpe_mm(const float* y_pred, const float* y_true, int frames, int joints);

/// Mean per-joint rotation error, degrees, geodesic: arccos((tr(R_true^T R_pred) - 1) / 2).
double mpjre_deg(const float* y_pred, const float* y_true, int frames, int joints);

/// Mean per-marker position error, mm, markers rebuilt from the joints by the layout's rigid
/// skinning p_WM = p_WJ + R_WJ p_JM, for both sequences. `offsets_mm`: markers * 3 (p_JM).
double mpmpe_mm(const float* y_pred, const float* y_true, int frames, int joints, const BoundLayout& layout,
                const float* offsets_mm);

/// Mean acceleration error, mm/frame^2: mean over interior frames and joints of
/// |a_pred - a_true| with a_t = p_{t+1} - 2 p_t + p_{t-1}. 0 for fewer than 3 frames.
double acceleration_error_mm(const float* y_pred, const float* y_true, int frames, int joints);

}  // namespace usolver::motion
