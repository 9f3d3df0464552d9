#include "usolver/replay/demo_capture.hpp"

#include "usolver/core/data_dir.hpp"

namespace usolver {

std::string demo_capture_path() { return data_path("data/cmu_01_01.c3d"); }

}  // namespace usolver
