// usolver-compare: U-Solver and its baselines side by side on the same data and protocols
// (docs/baselines.md): one markdown table, and with --robustness the paper's Fig. 8 as an SVG.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "usolver/core/data_dir.hpp"
#include "usolver/evaluation/evaluation.hpp"
#include "usolver/tools/solver_flags.hpp"
#include "usolver/tools/tool_main.hpp"

namespace {

using namespace usolver;
using namespace usolver::network;

struct Options {
  std::vector<std::string> solvers{"usolver", "usolver-stream", "resnet", "resnet-sg", "ik"};
  std::string data = shared_data_dir(), json, robustness;
  int max_takes = 0, curve_takes = 12, threads = 2;
  bool offline_only = false, free_joints = false;
};

// "NAME" or "NAME=MODEL": a solver and the model file it runs (empty: its shipped one).
struct SolverSpec {
  std::string name, model;
  explicit SolverSpec(const std::string& s) {
    const auto eq = s.find('=');
    name = s.substr(0, eq);
    if (eq != std::string::npos) model = s.substr(eq + 1);
  }
  std::string label() const { return model.empty() ? name : name + " (" + std::filesystem::path(model).stem().string() + ")"; }
  std::unique_ptr<TakeSolver> make(int threads) const { return make_take_solver(name, model, 16, threads); }
};

// One line of the robustness curve: the noise varied and its values.
struct Sweep {
  std::string name, unit;
  std::vector<double> values;
  void (*apply)(motion::CorruptionConfig&, double);
};

std::string training_windows(const TakeSolver& solver) {
  if (solver.parameter_count() == 0 || solver.info().training.empty()) return "-";  // nothing learnt
  const auto t = nlohmann::json::parse(solver.info().training, nullptr, false);
  return t.is_object() && t.contains("windows") ? std::to_string(t["windows"].get<long long>()) : "-";
}

// Three panels (one per noise) of MPJPE against the noise's value, a line per solver.
std::string robustness_svg(const std::vector<Sweep>& sweeps, const std::vector<std::string>& solvers,
                           const std::vector<std::vector<std::vector<double>>>& mpjpe) {  // [sweep][solver][value]
  const double W = 300, H = 240, left = 50, top = 30, pw = 230, ph = 160;
  double ymax = 10;
  for (const auto& s : mpjpe)
    for (const auto& line : s)
      for (double v : line) ymax = std::max(ymax, v);
  ymax = std::ceil(ymax / 10) * 10;
  const char* colours[] = {"#1f77b4", "#d62728", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b"};
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W * sweeps.size() << "' height='" << H + 30
    << "' font-family='sans-serif' font-size='11'>\n<rect width='100%' height='100%' fill='white'/>\n";
  for (std::size_t p = 0; p < sweeps.size(); ++p) {
    const double x0 = p * W + left;
    const auto& v = sweeps[p].values;
    auto X = [&](double x) { return x0 + (x - v.front()) / (v.back() - v.front()) * pw; };
    auto Y = [&](double y) { return top + ph - y / ymax * ph; };
    o << "<rect x='" << x0 << "' y='" << top << "' width='" << pw << "' height='" << ph << "' fill='none' stroke='#888'/>\n";
    for (int k = 0; k <= 4; ++k) {
      const double y = ymax * k / 4;
      o << "<text x='" << x0 - 4 << "' y='" << Y(y) + 4 << "' text-anchor='end'>" << y << "</text>\n";
      o << "<line x1='" << x0 << "' x2='" << x0 + pw << "' y1='" << Y(y) << "' y2='" << Y(y) << "' stroke='#eee'/>\n";
    }
    for (double x : v) o << "<text x='" << X(x) << "' y='" << top + ph + 14 << "' text-anchor='middle'>" << x << "</text>\n";
    o << "<text x='" << x0 + pw / 2 << "' y='" << top + ph + 30 << "' text-anchor='middle'>" << sweeps[p].name << " " << sweeps[p].unit << "</text>\n";
    o << "<text x='" << x0 - 36 << "' y='" << top - 10 << "'>MPJPE mm</text>\n";
    for (std::size_t s = 0; s < solvers.size(); ++s) {
      o << "<polyline fill='none' stroke-width='2' stroke='" << colours[s % 6] << "' points='";
      for (std::size_t i = 0; i < v.size(); ++i) o << X(v[i]) << "," << Y(mpjpe[p][s][i]) << " ";
      o << "'/>\n";
      if (p == 0)
        o << "<text x='" << x0 + 8 << "' y='" << top + 14 + 13 * s << "' fill='" << colours[s % 6] << "'>" << solvers[s] << "</text>\n";
    }
  }
  o << "</svg>\n";
  return o.str();
}

int compare(const Options& o) {
  configure_torch(o.threads);
  const Evaluation eval(o.data, o.max_takes);
  const motion::CorruptionConfig paper;
  std::printf("| solver | parameters | training windows | data | protocol | MPJPE mm | MPJRE deg | MPMPE mm | accel error mm/frame^2 | solve rate frames/s |\n");
  std::printf("|---|---:|---:|---|---|---:|---:|---:|---:|---:|\n");
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& spec : o.solvers) {
    const SolverSpec s(spec);
    const std::string name = s.label();
    const auto solver = s.make(o.threads);
    if (o.free_joints && !solver->publish_free_joints()) spdlog::info("{}: no free joints to score (its pose is a fit)", name);
    auto results = eval.synthetic(*solver, "paper (0.1, 0.1, 0.3 m)", paper, !o.offline_only);
    for (const auto& r : eval.real(*solver, !o.offline_only)) results.push_back(r);
    if (!o.offline_only)
      for (const auto& r : eval.calibrated(*solver, "paper (0.1, 0.1, 0.3 m)", paper)) results.push_back(r);
    for (const auto& r : results) {
      const bool synthetic = r.noise != "real";
      // A row scored from another row's solve (an actor schedule) has no time of its own.
      const std::string rate = r.solve_seconds > 0 ? std::to_string(std::lround(r.frames / r.solve_seconds)) : "-";
      std::printf("| %s | %lld | %s | %s | %s | %.1f | %.1f | %.1f | %.2f | %s |\n", name.c_str(),
                  static_cast<long long>(solver->parameter_count()), training_windows(*solver).c_str(),
                  synthetic ? "synthetic test, paper noise" : r.data.substr(0, r.data.find(" (")).c_str(),
                  (r.protocol + (r.calibrations_refused ? " (" + std::to_string(r.calibrations_refused) + " refused)" : "")).c_str(), r.mpjpe_mm, r.mpjre_deg,
                  r.mpmpe_mm, r.accel_error_mm, rate.c_str());
      std::fflush(stdout);
      nlohmann::json row = r;
      row["solver"] = name;
      row["parameters"] = solver->parameter_count();
      rows.push_back(std::move(row));
    }
  }
  nlohmann::json curve = nlohmann::json::array();
  if (!o.robustness.empty()) {
    // The paper's Fig. 8: trained at (0.1, 0.1, 0.3 m), tested varying one parameter at a time.
    const std::vector<Sweep> sweeps{
        {"occlusion sigma_o", "", {0.0, 0.1, 0.2, 0.3, 0.4}, [](motion::CorruptionConfig& c, double v) { c.sigma_occlusion = v; }},
        {"shift sigma_s", "", {0.0, 0.1, 0.2, 0.3, 0.4}, [](motion::CorruptionConfig& c, double v) { c.sigma_shift = v; }},
        {"shift range beta", "(m)", {0.1, 0.2, 0.3, 0.4, 0.5}, [](motion::CorruptionConfig& c, double v) { c.beta_mm = 1000 * v; }}};
    std::vector<SolverSpec> specs;
    std::vector<std::string> curve_solvers;
    for (const auto& s : o.solvers) {
      SolverSpec spec(s);
      if (spec.name == "resnet-sg" || spec.name == "usolver-stream") continue;  // the paper's three
      curve_solvers.push_back(spec.label());
      specs.push_back(std::move(spec));
    }
    std::vector<std::vector<std::vector<double>>> mpjpe(sweeps.size(), std::vector<std::vector<double>>(curve_solvers.size()));
    std::printf("\nRobustness (%s, offline protocol): MPJPE mm\n\n| noise | value |", eval.synthetic_label(o.curve_takes).c_str());
    for (const auto& s : curve_solvers) std::printf(" %s |", s.c_str());
    std::string rule = "|---|---:|";
    for (std::size_t s = 0; s < curve_solvers.size(); ++s) rule += "---:|";
    std::printf("\n%s\n", rule.c_str());
    std::vector<std::unique_ptr<TakeSolver>> solvers;
    for (const auto& s : specs) solvers.push_back(s.make(o.threads));
    for (std::size_t p = 0; p < sweeps.size(); ++p)
      for (double v : sweeps[p].values) {
        motion::CorruptionConfig c = paper;
        sweeps[p].apply(c, v);
        std::printf("| %s | %g |", sweeps[p].name.c_str(), v);
        for (std::size_t s = 0; s < solvers.size(); ++s) {
          const double e = eval.synthetic(*solvers[s], sweeps[p].name, c, false, o.curve_takes)[0].mpjpe_mm;
          mpjpe[p][s].push_back(e);
          std::printf(" %.1f |", e);
          curve.push_back({{"noise", sweeps[p].name}, {"value", v}, {"solver", curve_solvers[s]}, {"mpjpe_mm", e}});
        }
        std::printf("\n");
        std::fflush(stdout);
      }
    std::ofstream svg(o.robustness);
    if (!svg) throw BadInputError(o.robustness + ": cannot write");
    svg << robustness_svg(sweeps, curve_solvers, mpjpe);
  }
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    if (!out) throw BadInputError(o.json + ": cannot write");
    out << nlohmann::json{{"table", rows}, {"robustness", curve}}.dump(1) << "\n";
  }
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"U-Solver against its baselines on the same data and protocols: a markdown table (and the robustness curve).", "usolver-compare"};
  Options o;
  const CLI::Validator known_solver(
      [](std::string& spec) {
        const auto names = take_solver_list();
        const std::string name = SolverSpec(spec).name;
        return std::find(names.begin(), names.end(), name) != names.end() ? std::string() : "no solver named '" + name + "'";
      },
      "NAME[=MODEL]");
  app.add_option("--solvers", o.solvers,
                 "solvers to compare, each with its shipped model or NAME=MODEL with another file:" + take_solver_help())
      ->delimiter(',')->check(known_solver)->capture_default_str();
  add_free_joints_flag(app, o.free_joints);
  app.add_flag("--offline", o.offline_only, "the offline protocol alone, no live or calibrated rows (live solves a window per frame: minutes per window model)");
  app.add_option("--data", o.data, kSharedDataHelp)->check(CLI::ExistingDirectory);
  app.add_option("--max-takes", o.max_takes, "synthetic test takes in the table (0 = all 49)");
  app.add_option("--robustness", o.robustness, "also sweep the noise (the paper's Fig. 8) and draw it into this SVG");
  app.add_option("--curve-takes", o.curve_takes, "synthetic test takes per point of the curve")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--json", o.json, "also write every number here");
  app.add_option("--threads", o.threads, "LibTorch threads")->check(CLI::Range(1, 256));
  return tool_main(app, argc, argv, [&] { return compare(o); });
}
