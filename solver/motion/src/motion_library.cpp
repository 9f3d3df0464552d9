#include "usolver/motion/motion_library.hpp"

#include <atomic>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/joint_values.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::motion {

std::vector<Vec3> profile_rest_offsets(const Skeleton& s, const SkeletonProfile& p) {
  // Rest positions: every rotation is the identity at rest.
  std::vector<Vec3> rest(s.size());
  for (int j = 0; j < s.size(); ++j) rest[j] = (s.parents[j] < 0 ? Vec3::Zero() : rest[s.parents[j]]) + s.offsets_mm[j];
  std::vector<Vec3> out;
  for (int k = 0; k < p.size(); ++k) out.push_back(k == 0 ? Vec3::Zero() : Vec3(rest[p.source[k]] - rest[p.source[p.parents[k]]]));
  return out;
}

ProfileTake to_profile_take(const Take& take, const SkeletonProfile& p) {
  const Skeleton& s = take.skeleton;
  ProfileTake out;
  out.rate_hz = take.motion.rate_hz;
  out.first_frame = take.motion.first_frame;
  out.parents = p.parents;
  out.offsets_mm = profile_rest_offsets(s, p);
  std::vector<int> between;  // the dropped joints between kept ones: they must not rotate
  for (int k = 1; k < p.size(); ++k)
    for (int a = s.parents[p.source[k]]; a != p.source[p.parents[k]]; a = s.parents[a]) between.push_back(a);
  const int frames = take.motion.frame_count();
  out.root_mm.resize(frames);
  out.R_WJ.resize(static_cast<std::size_t>(frames) * p.size());
  GlobalPose g;
  for (int f = 0; f < frames; ++f) {
    const Quat* local = take.motion.frame_local(f, s.size());
    for (int a : between)
      if (local[a].angularDistance(Quat::Identity()) > 1e-6)
        throw BadInputError(take.motion.name + ": frame " + std::to_string(f + take.motion.first_frame) + ": joint " +
                            s.names[a] + " rotates, but the skeleton profile drops it between kept joints");
    forward_kinematics(s, take.motion.root_mm[f], local, g);
    out.root_mm[f] = g.p_WJ[0].cast<float>();
    for (int k = 0; k < p.size(); ++k) out.R_WJ[static_cast<std::size_t>(f) * p.size() + k] = Quat(g.R_WJ[p.source[k]]).cast<float>();
  }
  return out;
}

void profile_pose(const ProfileTake& take, int frame, const double* offset_scale, double root_scale,
                  std::vector<Mat3>& R_WJ, std::vector<Vec3>& p_WJ) {
  const int n = static_cast<int>(take.offsets_mm.size());
  R_WJ.resize(n);
  p_WJ.resize(n);
  const Eigen::Quaternionf* q = take.R_WJ.data() + static_cast<std::size_t>(frame) * n;
  for (int k = 0; k < n; ++k) R_WJ[k] = q[k].cast<double>().toRotationMatrix();
  p_WJ[0] = take.root_mm[frame].cast<double>() * root_scale;
  for (int k = 1; k < n; ++k) {
    const double s = offset_scale ? offset_scale[k] : 1.0;
    p_WJ[k] = p_WJ[take.parents[k]] + R_WJ[take.parents[k]] * (take.offsets_mm[k] * s);
  }
}

MotionLibrary MotionLibrary::load(const std::string& data_dir, const SkeletonProfile& profile, const DataSplit& split,
                                  const std::vector<Split>& splits, int threads) {
  MotionLibrary lib;
  lib.profile = profile;
  std::vector<ManifestEntry> wanted;
  for (const auto& e : read_manifest(data_dir + "/motion/manifest.csv")) {
    const Split s = split.of(e.subject);
    for (Split w : splits)
      if (s == w) wanted.push_back(e);
  }
  std::map<std::string, std::shared_ptr<const AsfSkeleton>> asfs;
  for (const auto& e : wanted)
    if (!asfs.count(e.asf)) asfs[e.asf] = std::make_shared<const AsfSkeleton>(read_asf(data_dir + "/" + e.asf));
  lib.takes.resize(wanted.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    for (std::size_t i; (i = next++) < wanted.size();) {
      try {
        const ManifestEntry& e = wanted[i];
        const Take take = read_amc(*asfs.at(e.asf), data_dir + "/" + e.amc, e.fps);
        SkeletonProfile bound = profile;
        bound.bind(take.skeleton);
        ProfileTake t = to_profile_take(take, bound);
        t.subject = e.subject;
        t.take = e.take;
        t.split = split.of(e.subject);
        lib.takes[i] = std::move(t);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (!lib.takes.empty()) lib.profile.parents = lib.takes[0].parents;
  return lib;
}

std::vector<float> profile_joint_values(const ProfileTake& take, int first, int count) {
  const auto J = take.parents.size();
  std::vector<float> y(static_cast<std::size_t>(count) * J * kJointValues);
  std::vector<Mat3> R;
  std::vector<Vec3> p;
  for (int t = 0; t < count; ++t) {
    profile_pose(take, first + t, nullptr, 1.0, R, p);
    for (std::size_t j = 0; j < J; ++j) write_joint_values(R[j], p[j], &y[(static_cast<std::size_t>(t) * J + j) * kJointValues]);
  }
  return y;
}

const ProfileTake& MotionLibrary::reference_take() const {
  if (takes.empty()) throw BadInputError("the motion library has no take");
  for (const auto& t : takes)
    if (t.subject == "01") return t;
  return takes.front();
}

}  // namespace usolver::motion
