#pragma once
#include <string>

namespace usolver {

/// The bundled real capture (CMU subject 01, take 01; 23 s at 120 Hz, 41 Vicon markers):
/// data/cmu_01_01.c3d under the data folder (usolver/core/data_dir.hpp).
std::string demo_capture_path();

}  // namespace usolver
