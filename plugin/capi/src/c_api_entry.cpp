// usolver_get_api, and the table it returns on a CPU that cannot run the rest of the library:
// every call there fails with USOLVER_ERROR_CPU and says why, where the working table would crash
// on its first instruction the CPU lacks. Built for the baseline x86-64 (CMakeLists.txt) and, like
// cpu_features.cpp, without inline library code, which would be shared with the other half.
#include <cstdint>

#include "c_api_table.hpp"
#include "usolver/core/cpu_features.hpp"

namespace usolver::c_abi {

void default_options(usolver_options* out) {
  if (!out) return;
  *out = usolver_options{};
  out->struct_size = sizeof(usolver_options);
  out->solver = "usolver";
  out->threads = 1;
  out->frames_in_flight = 512;
  out->poses_queued = 256;
  out->max_subjects = 16;
  out->online_calibration = 1;
  out->subject_timeout_s = 5;
  out->max_marker_distance_mm = 20000;
  out->calibration_nice = 5;
  out->refine_with_actor = 1;
}

namespace {

char cpu_message[320];

const char* version() { return USOLVER_VERSION; }
const char* last_error() { return cpu_message; }
usolver_result create(const char*, const char*, const usolver_options*, usolver_engine** out) {
  if (out) *out = nullptr;
  return USOLVER_ERROR_CPU;
}
void destroy(usolver_engine*) {}
usolver_result push_frame(usolver_engine*, const usolver_marker_frame*) { return USOLVER_ERROR_CPU; }
usolver_result take_next_pose(usolver_engine*, int32_t, usolver_pose*) { return USOLVER_ERROR_CPU; }
usolver_result take_latest_pose(usolver_engine*, const char*, usolver_pose*) { return USOLVER_ERROR_CPU; }
usolver_result flush(usolver_engine*) { return USOLVER_ERROR_CPU; }
usolver_result get_skeleton(const usolver_engine*, usolver_skeleton*) { return USOLVER_ERROR_CPU; }
uint32_t marker_slot_count(const usolver_engine*) { return 0; }
const char* marker_slot(const usolver_engine*, uint32_t) { return nullptr; }
usolver_result get_counters(const usolver_engine*, usolver_counters*) { return USOLVER_ERROR_CPU; }
usolver_result get_subject_skeleton(usolver_engine*, const char*, usolver_skeleton*) { return USOLVER_ERROR_CPU; }
usolver_result get_calibration(const usolver_engine*, const char*, usolver_calibration*) { return USOLVER_ERROR_CPU; }
usolver_result freeze_calibration(usolver_engine*, const char*) { return USOLVER_ERROR_CPU; }
usolver_result set_actor(usolver_engine*, const char*, const char*) { return USOLVER_ERROR_CPU; }

const usolver_api unsupported_cpu_api_v3 = {
    3, sizeof(usolver_api), version, default_options, create, destroy,
    push_frame, take_next_pose, take_latest_pose, flush, get_skeleton, marker_slot_count,
    marker_slot, get_counters, last_error, get_subject_skeleton, get_calibration, freeze_calibration, set_actor,
};
const usolver_api unsupported_cpu_api_v1 = {
    1, api_size_v2, version, default_options, create, destroy,
    push_frame, take_next_pose, take_latest_pose, flush, get_skeleton, marker_slot_count,
    marker_slot, get_counters, last_error, nullptr, nullptr, nullptr, nullptr,  // ABI 3's calls: past its struct_size
};
const usolver_api unsupported_cpu_api_v2 = {
    2, api_size_v2, version, default_options, create, destroy,
    push_frame, take_next_pose, take_latest_pose, flush, get_skeleton, marker_slot_count,
    marker_slot, get_counters, last_error, nullptr, nullptr, nullptr, nullptr,  // ABI 3's calls: past its struct_size
};

}  // namespace
}  // namespace usolver::c_abi

extern "C" const usolver_api* usolver_get_api(std::uint32_t abi_version) {
  using namespace usolver;
  if (abi_version < 1 || abi_version > 3) return nullptr;
  if (missing_cpu_features()[0] == '\0') return c_abi::working_api(abi_version);
  static const int written =  // once, however many threads ask
      describe_missing_cpu_features("libusolver.so", c_abi::cpu_message, sizeof c_abi::cpu_message);
  if (written <= 0) return nullptr;
  return abi_version == 1 ? &c_abi::unsupported_cpu_api_v1 : abi_version == 2 ? &c_abi::unsupported_cpu_api_v2 : &c_abi::unsupported_cpu_api_v3;
}
