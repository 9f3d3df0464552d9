// usolver-data: the training-data factory's command line (summary, synth, calibrate, oracle-actor,
// layout-stats, skeletons, crosscheck).
#include <cstdio>
#include <filesystem>

#include "usolver/core/data_dir.hpp"
#include "usolver/fit/oracle_actor.hpp"
#include "usolver/fit/proportions.hpp"
#include "usolver/motion/skeleton_file.hpp"
#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/bvh.hpp"
#include "usolver/motion/layout_calibration.hpp"
#include "usolver/motion/layout_model.hpp"
#include "usolver/motion/paired_take.hpp"
#include "usolver/motion/subject_randomizer.hpp"
#include "usolver/motion/take_comparison.hpp"
#include "usolver/motion/window_generator.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/replay/c3d_writer.hpp"
#include "usolver/tools/tool_main.hpp"

namespace {

using namespace usolver;
using namespace usolver::motion;

MarkerTrajectories to_trajectories(const C3dTake& c3d) {
  MarkerTrajectories m;
  m.labels = c3d.labels;
  m.frame_count = static_cast<int>(c3d.frame_count);
  m.positions_mm = c3d.positions_mm;
  m.valid = c3d.valid;
  return m;
}

// A real capture and its solve: the solve, the profile bound to its skeleton, the capture, and
// the shift that pairs them (solve frame f is capture frame f + shift).
struct PairedFiles {
  Take solve;
  SkeletonProfile profile;
  C3dTake c3d;
  int shift = 0;
};

PairedFiles read_paired(const std::string& c3d_path, const std::string& asf_path, const std::string& amc_path, int amc_first_c3d_frame) {
  PairedFiles p;
  p.solve = read_amc(read_asf(asf_path), amc_path);
  p.profile = load_skeleton_profile(default_skeleton_profile_path());
  p.profile.bind(p.solve.skeleton);
  p.c3d = read_c3d(c3d_path);
  p.shift = solve_to_capture_shift(p.solve, p.c3d.first_frame, amc_first_c3d_frame);
  return p;
}

int calibrate(const std::string& c3d_path, const std::string& asf_path, const std::string& amc_path,
              int amc_first_c3d_frame, const std::string& layout_in, const std::string& layout_out,
              const std::string& command) {
  const PairedFiles p = read_paired(c3d_path, asf_path, amc_path, amc_first_c3d_frame);
  const LayoutCalibration cal = calibrate_layout(load_marker_layout(layout_in), p.profile, p.solve, to_trajectories(p.c3d), p.shift);
  std::printf("| marker | joint | offset_mm (x, y, z) | RMS residual mm | frames | best-fitting joint (RMS mm) |\n");
  std::printf("|---|---|---|---:|---:|---|\n");
  double sum = 0;
  for (const auto& f : cal.fits) {
    sum += f.rms_mm;
    std::printf("| %s | %s | %.1f, %.1f, %.1f | %.1f | %d | %s%s (%.1f) |\n", f.marker.c_str(), f.joint.c_str(),
                f.offset_mm.x(), f.offset_mm.y(), f.offset_mm.z(), f.rms_mm, f.frames,
                f.best_joint == f.joint ? "" : "**", f.best_joint.c_str(), f.best_rms_mm);
  }
  std::printf("\nmean per-marker RMS residual: %.1f mm over %zu markers\n", sum / cal.fits.size(), cal.fits.size());
  std::printf("FK root vs waist-marker centroid (%d frames): mean distance %.1f mm; centroid at (%.1f, %.1f, %.1f) mm "
              "in the root frame; rigid residual %.1f mm RMS\n",
              cal.root.frames, cal.root.mean_distance_mm, cal.root.offset_in_root_mm.x(), cal.root.offset_in_root_mm.y(),
              cal.root.offset_in_root_mm.z(), cal.root.rigid_rms_mm);
  std::printf("rigid residual by frame shift:");
  for (const auto& [s, r] : cal.root.rms_by_shift) std::printf(" %+d: %.1f", s, r);
  std::printf(" mm\n");
  if (!layout_out.empty()) {
    MarkerLayout layout = cal.layout;
    layout.calibration = command;
    save_marker_layout(layout, layout_out);
    spdlog::info("wrote {}", layout_out);
  }
  return exit_ok;
}

// The actor a take's Vicon solve implies (what a stage's own calibration, a Vicon VSK, holds):
// the bones of the take's ASF reduced to the profile, and each marker's offset fitted to the solve
// (calibrate_layout, closed form per marker). The reference usolver-calibrate is scored against.
int oracle_actor(const std::string& c3d_path, const std::string& asf_path, const std::string& amc_path, int amc_first_c3d_frame,
                 const std::string& layout_in, const std::string& out, const std::string& command) {
  const PairedFiles p = read_paired(c3d_path, asf_path, amc_path, amc_first_c3d_frame);
  int samples = 0;
  fit::Actor a = fit::oracle_actor(p.solve, p.profile, to_trajectories(p.c3d), p.shift, load_marker_layout(layout_in), &samples);
  a.name = "oracle " + std::filesystem::path(amc_path).stem().string();
  a.source = command;
  fit::save_actor(a, out);
  std::printf("oracle actor of %s: %zu joints from %s, %zu marker offsets fitted to the solve over %d marker samples, RMS residual %.1f mm\n",
              c3d_path.c_str(), a.joints.size(), asf_path.c_str(), a.markers.size(), samples, a.rms_mm);
  spdlog::info("wrote {}", out);
  return exit_ok;
}

// Fits the layout model to calibrated layouts and prints what it draws beside them.
int layout_stats(const std::vector<std::string>& calibration_paths, const std::string& population_path, const std::string& name,
                 const std::string& out_path, int draws, std::uint64_t seed, const std::string& command) {
  std::vector<MarkerLayout> cals;
  for (const auto& p : calibration_paths) cals.push_back(load_marker_layout(p));
  const PopulationSpread population = load_population_spread(population_path);
  MarkerLayout model = fit_layout_model(cals, population, name);
  model.calibration = command;
  const int M = model.size();
  // Draw actors with the body held at the reference size: the layout's own variety.
  RandomizationConfig config;
  config.body_scale = config.bone_scale = 0;
  BoundLayout bound;
  bound.joint.assign(M, 0);
  bound.offset_mm.resize(M);
  Rng rng(seed, 0);
  std::vector<SubjectSample> drawn;
  for (int i = 0; i < draws; ++i) drawn.push_back(sample_subject(config, model, bound, {Vec3::Zero()}, {-1}, rng));
  std::printf("Layout model %s: %d markers from %zu calibrations (%s) and the population spreads of %s\n\n", name.c_str(), M,
              cals.size(), [&] {
                std::string s;
                for (const auto& p : calibration_paths) s += (s.empty() ? "" : ", ") + p;
                return s;
              }().c_str(), population_path.c_str());
  std::printf("| marker | joint | group | mean offset mm (x, y, z) | sigma mm (x / y / z) | drawn sigma mm (%d draws) |", draws);
  for (std::size_t c = 0; c < cals.size(); ++c) std::printf(" calibration %zu: offset mm, residual mm, worst axis in sigmas |", c + 1);
  std::printf("\n|---|---|---|---|---|---|");
  for (std::size_t c = 0; c < cals.size(); ++c) std::printf("---|");
  std::printf("\n");
  for (int m = 0; m < M; ++m) {
    const MarkerPlacement& p = model.markers[m];
    Vec3 sq = Vec3::Zero();
    for (const auto& d : drawn) sq += (d.marker_offset_mm[m] - p.offset_mm).cwiseAbs2();
    const Vec3 s = (sq / draws).cwiseSqrt();
    std::printf("| %s | %s | %s | %.1f, %.1f, %.1f | %.1f / %.1f / %.1f | %.1f / %.1f / %.1f |", p.name.c_str(), p.joint.c_str(),
                p.group.empty() ? "-" : p.group.c_str(), p.offset_mm.x(), p.offset_mm.y(), p.offset_mm.z(), p.sigma_mm.x(),
                p.sigma_mm.y(), p.sigma_mm.z(), s.x(), s.y(), s.z());
    for (const auto& c : cals) {
      const Vec3 o = c.markers[m].offset_mm;
      std::printf(" %.1f, %.1f, %.1f; %.1f; %.1f |", o.x(), o.y(), o.z(), c.markers[m].residual_mm,
                  ((o - p.offset_mm).cwiseAbs().array() / p.sigma_mm.array().max(1e-9)).maxCoeff());
    }
    std::printf("\n");
  }
  // The same marker of two actors: how far apart, on average over the markers.
  auto apart = [&](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double sum = 0;
    for (int m = 0; m < M; ++m) sum += (a[m] - b[m]).norm();
    return sum / M;
  };
  double drawn_pairs = 0;
  for (int i = 0; i + 1 < draws; i += 2) drawn_pairs += apart(drawn[i].marker_offset_mm, drawn[i + 1].marker_offset_mm);
  std::printf("\nmean distance between the same marker of two drawn actors: %.1f mm (over %d pairs)\n", drawn_pairs / (draws / 2), draws / 2);
  for (std::size_t a = 0; a < cals.size(); ++a)
    for (std::size_t b = a + 1; b < cals.size(); ++b) {
      std::vector<Vec3> oa, ob;
      for (int m = 0; m < M; ++m) oa.push_back(cals[a].markers[m].offset_mm), ob.push_back(cals[b].markers[m].offset_mm);
      std::printf("between calibrations %zu and %zu: %.1f mm\n", a + 1, b + 1, apart(oa, ob));
    }
  if (!out_path.empty()) {
    save_marker_layout(model, out_path);
    spdlog::info("wrote {}", out_path);
  }
  return exit_ok;
}

// Who an ASF under the data folder belongs to, as motion/manifest.csv names subjects:
// motion/hdm05/HDM_bd.asf is hdm05-bd, motion/cmu/05/05_11.asf and real/cmu-05_13/05.asf are 05
// (leave-one-out drops a person's every file).
std::string subject_of(const std::filesystem::path& asf) {
  const std::string dir = asf.parent_path().filename().string(), stem = asf.stem().string();
  if (dir == "hdm05") return "hdm05-" + (stem.rfind("HDM_", 0) == 0 ? stem.substr(4) : stem);
  if (dir.rfind("cmu-", 0) == 0) return dir.substr(4, dir.find('_') - 4);
  return dir;
}

// Every ASF under data_dir reduced to the profile: what fit::learn_proportions learns from.
int skeletons(const std::string& data_dir, const std::string& out_path, double ridge, const std::string& command) {
  const SkeletonProfile profile = load_skeleton_profile(default_skeleton_profile_path());
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(data_dir))
    if (e.is_regular_file() && e.path().extension() == ".asf") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  fit::SkeletonSamples out;
  out.joints = profile.joints;
  for (const auto& f : files)
    out.samples.push_back({subject_of(f), std::filesystem::relative(f, data_dir).string(), profile_bones_of_file(f.string(), profile)});
  if (out.samples.empty()) throw BadInputError(data_dir + ": no ASF files under it");
  fit::save_skeleton_samples(out, "`" + command + "`: every ASF of ../shared/data (CMU: mocap.cs.cmu.edu, created with funding from NSF "
                             "EIA-0196217; HDM05: Mueller et al., Documentation Mocap Database HDM05, CG-2007-2, CC BY-SA 3.0) reduced to the profile",
                             out_path);
  std::size_t people = 0;
  for (std::size_t i = 0; i < out.samples.size(); ++i) {
    bool first = true;
    for (std::size_t k = 0; k < i; ++k) first = first && out.samples[k].subject != out.samples[i].subject;
    people += first;
  }
  // Leave-one-out: each person's bones predicted from their limbs by the model learnt without them,
  // against the template (subject 01's bones scaled by the limbs' total).
  std::vector<double> predicted(profile.joints.size(), 0), scaled(profile.joints.size(), 0);
  const std::vector<Vec3>* templ = nullptr;
  for (const auto& s : out.samples)
    if (s.subject == "01") templ = &s.bones_mm;
  int n = 0;
  for (const auto& s : out.samples) {
    if (!templ || s.subject == "01") continue;
    const fit::ProportionModel model = fit::learn_proportions(out, s.subject, ridge);
    const Eigen::VectorXd lengths = fit::limb_lengths_mm(model, s.bones_mm);
    const std::vector<Vec3> bones = fit::predict_bones(model, lengths);
    const double scale = lengths.sum() / fit::limb_lengths_mm(model, *templ).sum();
    for (std::size_t j = 1; j < bones.size(); ++j)
      predicted[j] += (bones[j] - s.bones_mm[j]).norm(), scaled[j] += ((*templ)[j] * scale - s.bones_mm[j]).norm();
    ++n;
  }
  std::printf("%zu skeletons of %zu people, from %s\n\n", out.samples.size(), people, data_dir.c_str());
  std::printf("Leave-one-out over the %d skeletons not subject 01's: each bone's distance (mm) from its person's, predicted from\n"
              "the four limb lengths by the model learnt without that person (ridge %g mm^2), and as subject 01's bones scaled by\n"
              "the limbs' total.\n\n", n, ridge);
  std::printf("| bone (to joint) | predicted mm | subject 01 scaled mm |\n|---|---:|---:|\n");
  double sp = 0, ss = 0;
  for (std::size_t j = 1; j < profile.joints.size(); ++j) {
    if (n == 0) break;
    std::printf("| %s | %.1f | %.1f |\n", profile.joints[j].c_str(), predicted[j] / n, scaled[j] / n);
    sp += predicted[j] / n, ss += scaled[j] / n;
  }
  if (n > 0) std::printf("| **mean** | **%.1f** | **%.1f** |\n", sp / (profile.joints.size() - 1), ss / (profile.joints.size() - 1));
  spdlog::info("wrote {}: {} skeletons of {} people", out_path, out.samples.size(), people);
  return exit_ok;
}

int crosscheck(const std::string& asf_path, const std::string& amc_path, const std::string& bvh_path, double bvh_mm,
               int shift) {
  const AsfSkeleton asf = read_asf(asf_path);
  const Take amc = read_amc(asf, amc_path);
  WorldFrame frame = asf_to_c3d(asf.length_unit);
  frame.mm_per_unit = bvh_mm;
  const Take bvh = read_bvh(bvh_path, frame);
  std::printf("%s (%d frames) vs %s (%d frames), BVH unit %.4f mm, BVH frame = AMC frame + %d\n", amc_path.c_str(),
              amc.motion.frame_count(), bvh_path.c_str(), bvh.motion.frame_count(), bvh_mm, shift);
  std::printf("| joint | same rest chain | position p50 / max mm | bone vector p50 / p99 / max mm |\n|---|---|---|---|\n");
  for (const auto& g : compare_takes(amc, bvh, asf_bone_names(bvh.skeleton), shift))
    std::printf("| %s | %s | %s | %.3f / %.3f / %.3f |\n", g.joint.c_str(), g.same_rest_chain ? "yes" : "no",
                g.same_rest_chain ? (std::to_string(g.position_p50_mm).substr(0, 5) + " / " +
                                     std::to_string(g.position_max_mm).substr(0, 5)).c_str() : "-",
                g.bone_p50_mm, g.bone_p99_mm, g.bone_max_mm);
  return exit_ok;
}

int summary(const std::string& data_dir, const std::string& split_path, int frames, int stride) {
  const DataSplit split = load_data_split(split_path);
  const auto manifest = read_manifest(data_dir + "/motion/manifest.csv");
  const auto lib = MotionLibrary::load(data_dir, load_skeleton_profile(default_skeleton_profile_path()), split,
                                       {Split::train, Split::validation, Split::test}, 2);
  std::printf("data: %s (%zu takes); split file: %s\n", data_dir.c_str(), manifest.size(), split_path.c_str());
  std::printf("solved skeleton: %s, %d joints; windows of T = %d frames every %d frames\n\n", lib.profile.name.c_str(),
              lib.profile.size(), frames, stride);
  std::printf("| split | subjects | takes | frames | minutes | windows |\n|---|---|---:|---:|---:|---:|\n");
  for (Split s : {Split::train, Split::validation, Split::test}) {
    int takes = 0;
    long n = 0, windows = 0;
    for (const auto& t : lib.takes) {
      if (t.split != s) continue;
      ++takes;
      n += t.frame_count();
      if (t.frame_count() >= frames) windows += (t.frame_count() - frames) / stride + 1;
    }
    std::string subjects;
    for (const auto& sub : split.subjects[static_cast<int>(s)]) subjects += (subjects.empty() ? "" : " ") + sub;
    std::printf("| %s | %s | %d | %ld | %.1f | %ld |\n", to_string(s), subjects.c_str(), takes, n, n / 120.0 / 60.0, windows);
  }
  int short_takes = 0;
  for (const auto& t : lib.takes) short_takes += t.frame_count() < frames;
  std::printf("\n%d takes are shorter than %d frames and give no window.\n", short_takes, frames);
  return exit_ok;
}

CorruptionConfig parse_noise(const std::string& noise) {
  CorruptionConfig c;
  c.sigma_occlusion = c.sigma_shift = c.beta_mm = 0;
  if (noise.empty()) return c;
  double so, ss, beta;
  char tail;
  if (std::sscanf(noise.c_str(), "%lf,%lf,%lf%c", &so, &ss, &beta, &tail) != 3 || so < 0 || ss < 0 || beta < 0 ||
      so > 0.5 || ss > 0.5)
    throw std::invalid_argument("expected SIGMA_O,SIGMA_S,BETA_M with sigmas in [0, 0.5] and BETA_M >= 0 (e.g. 0.1,0.1,0.3), got '" + noise + "'");
  c.sigma_occlusion = so, c.sigma_shift = ss, c.beta_mm = beta * 1000.0;
  return c;
}

int synth(const std::string& asf_path, const std::string& amc_path, const std::string& out_path,
          const std::string& noise, std::uint64_t seed, bool randomize) {
  const AsfSkeleton asf = read_asf(asf_path);
  const Take take = read_amc(asf, amc_path);
  SkeletonProfile profile = load_skeleton_profile(default_skeleton_profile_path());
  profile.bind(take.skeleton);
  const MarkerLayout layout = load_marker_layout(default_marker_layout_path());
  const WindowSample s = synthesize_take(to_profile_take(take, profile), profile, layout, seed, randomize, parse_noise(noise));
  C3dTake c3d;
  c3d.labels = layout.names();
  c3d.rate_hz = take.motion.rate_hz;
  c3d.first_frame = take.motion.first_frame;
  c3d.frame_count = s.frames;
  c3d.point_count = s.markers;
  c3d.positions_mm = s.x;
  c3d.valid = s.observed;
  write_c3d(out_path, c3d);
  std::size_t occluded = 0;
  for (auto o : s.observed) occluded += o == 0;
  spdlog::info("wrote {}: {} frames of {} markers at {} Hz ({} layout, {:.1f} % occluded)", out_path, s.frames, s.markers,
               c3d.rate_hz, randomize ? "randomised" : "reference", 100.0 * occluded / s.observed.size());
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Skeletal motion, marker layouts and synthetic training windows", "usolver-data"};
  app.require_subcommand(1);
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(i ? argv[i] : "usolver-data");

  auto* cal = app.add_subcommand("calibrate", "fit a marker layout to a real capture and its skeletal solve");
  std::string c3d, asf, amc, layout_in = default_marker_layout_path(), layout_out;
  int amc_first_c3d_frame = 1;
  cal->add_option("--c3d", c3d, "the real capture")->required()->check(CLI::ExistingFile);
  cal->add_option("--asf", asf, "the solve's skeleton")->required()->check(CLI::ExistingFile);
  cal->add_option("--amc", amc, "the solve's motion")->required()->check(CLI::ExistingFile);
  cal->add_option("--amc-frame-1-is-c3d-frame", amc_first_c3d_frame, "C3D frame number of AMC frame 1");
  cal->add_option("--layout", layout_in, "template layout (marker -> joint, spreads)")->check(CLI::ExistingFile);
  cal->add_option("-o,--output", layout_out, "write the calibrated layout here");

  auto* oracle = app.add_subcommand("oracle-actor", "the actor a take's Vicon solve implies: the ASF's bones, marker offsets "
                                    "fitted to the solve (the reference for usolver-calibrate)");
  std::string oracle_out;
  oracle->add_option("--c3d", c3d, "the real capture")->required()->check(CLI::ExistingFile);
  oracle->add_option("--asf", asf, "the solve's skeleton")->required()->check(CLI::ExistingFile);
  oracle->add_option("--amc", amc, "the solve's motion")->required()->check(CLI::ExistingFile);
  oracle->add_option("--amc-frame-1-is-c3d-frame", amc_first_c3d_frame, "C3D frame number of AMC frame 1");
  oracle->add_option("--layout", layout_in, "marker layout (marker -> joint)")->check(CLI::ExistingFile);
  oracle->add_option("-o,--output", oracle_out, "ACTOR.json to write")->required();

  auto* stats = app.add_subcommand("layout-stats", "fit the layout model to calibrated layouts; print what it draws beside them");
  std::vector<std::string> calibrations;
  std::string population = default_population_spread_path(), model_name = "cmu41";
  int draws = 4000;
  std::uint64_t stats_seed = 1;
  stats->add_option("--calibration", calibrations, "a layout from usolver-data calibrate (repeatable)")->required()->check(CLI::ExistingFile);
  stats->add_option("--population", population, "measured population spreads and groups")->check(CLI::ExistingFile);
  stats->add_option("--name", model_name, "the model's name");
  stats->add_option("-o,--output", layout_out, "write the layout model here");
  stats->add_option("--draws", draws, "actors drawn for the printed spreads")->check(CLI::Range(2, 1000000));
  stats->add_option("--seed", stats_seed, "seed of the draws");

  auto* cc = app.add_subcommand("crosscheck", "compare an AMC with its BVH conversion joint by joint");
  std::string bvh;
  double bvh_mm = 0;
  int shift = 0;
  cc->add_option("--asf", asf, "skeleton")->required()->check(CLI::ExistingFile);
  cc->add_option("--amc", amc, "motion")->required()->check(CLI::ExistingFile);
  cc->add_option("--bvh", bvh, "its BVH conversion")->required()->check(CLI::ExistingFile);
  cc->add_option("--bvh-unit-mm", bvh_mm, "mm per BVH unit (default: the ASF's unit)");
  cc->add_option("--shift", shift, "BVH frame of AMC frame 1, minus 1 (1 when the BVH starts with a T-pose)");

  auto* sum = app.add_subcommand("summary", "print the motion data and its train / validation / test split");
  std::string data_dir = shared_data_dir(), split_path = default_data_split_path();
  int frames = 64, stride = 8;
  sum->add_option("--data", data_dir, kSharedDataHelp)->check(CLI::ExistingDirectory);
  sum->add_option("--split", split_path, "split file")->check(CLI::ExistingFile);
  sum->add_option("--frames", frames, "window length T")->check(CLI::Range(2, 100000));
  sum->add_option("--stride", stride, "window stride")->check(CLI::Range(1, 100000));

  auto* skel = app.add_subcommand("skeletons", "every ASF under the data folder reduced to the profile (what the calibration's "
                                  "proportions learn from); prints the proportions' leave-one-out error");
  std::string skeletons_out;
  skel->add_option("--data", data_dir, kSharedDataHelp)->check(CLI::ExistingDirectory);
  skel->add_option("-o,--output", skeletons_out, "SKELETONS.json to write")->required();
  double ridge = 200;
  skel->add_option("--ridge", ridge, "the printed leave-one-out table's shrinkage (fit::learn_proportions, mm^2 per skeleton; 20 predicts "
                   "exact limbs best, 200 is the calibration's)")->check(CLI::Range(0.0, 1e9));

  auto* syn = app.add_subcommand("synth", "write a take's synthetic markers as a C3D (41 CMU labels, mm)");
  std::string out, noise;
  std::uint64_t seed = 1;
  bool randomize = false;
  syn->add_option("--asf", asf, "skeleton")->required()->check(CLI::ExistingFile);
  syn->add_option("--amc", amc, "motion")->required()->check(CLI::ExistingFile);
  syn->add_option("-o,--output", out, "C3D to write")->required();
  syn->add_option("--noise", noise, "SIGMA_O,SIGMA_S,BETA_M: Holden occlusion / shift noise (paper: 0.1,0.1,0.3)")
      ->check([](const std::string& v) {
        try {
          parse_noise(v);
          return std::string();
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
      });
  syn->add_option("--seed", seed, "random seed");
  syn->add_flag("--randomize", randomize, "a random subject (proportions, layout, placement) instead of the reference");

  return tool_main(app, argc, argv, [&] {
    if (*sum) return summary(data_dir, split_path, frames, stride);
    if (*syn) return synth(asf, amc, out, noise, seed, randomize);
    if (*skel) return skeletons(data_dir, skeletons_out, ridge, command_line);
    if (*stats) return layout_stats(calibrations, population, model_name, layout_out, draws, stats_seed, command_line);
    if (*oracle) return oracle_actor(c3d, asf, amc, amc_first_c3d_frame, layout_in, oracle_out, command_line);
    if (*cal) return calibrate(c3d, asf, amc, amc_first_c3d_frame, layout_in, layout_out, command_line);
    if (bvh_mm <= 0) bvh_mm = asf_to_c3d(read_asf(asf).length_unit).mm_per_unit;
    return crosscheck(asf, amc, bvh, bvh_mm, shift);
  });
}
