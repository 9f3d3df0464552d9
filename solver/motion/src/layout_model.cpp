#include "usolver/motion/layout_model.hpp"

#include "usolver/motion/json_vec3.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "usolver/core/data_dir.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::motion {

std::string default_population_spread_path() { return data_path("profiles/cmu41_population.json"); }

PopulationSpread load_population_spread(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInputError(path + ": cannot open the population spreads");
  PopulationSpread p;
  std::string where = "the header";
  auto vec3 = [&](const nlohmann::json& v) {
    const Vec3 a = read_vec3(v, path + ": " + where);
    if (a.minCoeff() < 0) throw BadInputError(path + ": " + where + ": expected non-negative numbers, got " + v.dump());
    return a;
  };
  try {
    const auto j = nlohmann::json::parse(in);
    p.source = j.value("source", "");
    p.prior_sigma_mm = j.value("prior_sigma_mm", p.prior_sigma_mm);
    p.unreliable_residual_mm = j.value("unreliable_residual_mm", p.unreliable_residual_mm);
    for (const auto& g : j.at("groups")) {
      PopulationGroup group;
      group.name = g.at("name").get<std::string>();
      where = "group " + group.name;
      group.markers = g.at("markers").get<std::vector<std::string>>();
      if (g.contains("sigma_mm")) group.measured = true, group.sigma_mm = vec3(g.at("sigma_mm"));
      if (g.contains("shared")) {
        group.correlated = true;
        group.shared = vec3(g.at("shared"));
        if (group.shared.maxCoeff() > 1) throw BadInputError(path + ": " + where + ": expected shared in [0, 1]");
      }
      group.mirror_y = g.value("mirror_y", false);
      p.groups.push_back(group);
    }
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(path + ": " + where + ": expected population spreads (groups[] of name, markers, sigma_mm, shared): " + e.what());
  }
  return p;
}

MarkerLayout fit_layout_model(const std::vector<MarkerLayout>& cals, const PopulationSpread& pop, const std::string& name) {
  if (cals.empty()) throw BadInputError("layout model: expected at least one calibrated layout");
  const MarkerLayout& first = cals[0];
  for (const auto& c : cals) {
    if (c.size() != first.size()) throw BadInputError("layout model: " + c.name + " has " + std::to_string(c.size()) + " markers, " + first.name + " " + std::to_string(first.size()));
    for (int m = 0; m < c.size(); ++m)
      if (c.markers[m].name != first.markers[m].name || c.markers[m].joint != first.markers[m].joint)
        throw BadInputError("layout model: marker " + std::to_string(m) + " is " + c.markers[m].name + " on " + c.markers[m].joint +
                            " in one calibration and " + first.markers[m].name + " on " + first.markers[m].joint + " in another");
  }
  MarkerLayout model;
  model.name = name;
  model.skeleton = first.skeleton;
  for (const auto& g : pop.groups)
    if (g.correlated) model.groups.push_back({g.name, g.shared, g.mirror_y});
  for (int m = 0; m < first.size(); ++m) {
    MarkerPlacement p = first.markers[m];
    const PopulationGroup* measured = nullptr;
    for (const auto& g : pop.groups)
      if (std::find(g.markers.begin(), g.markers.end(), p.name) != g.markers.end()) {
        if (g.measured && !measured) measured = &g;
        if (g.correlated && p.group.empty()) p.group = g.name;
      }
    // Weighted mean: a calibration's residual says how well its solve explains that marker.
    Vec3 sum = Vec3::Zero();
    double wsum = 0, best_residual = 1e9;
    for (const auto& c : cals) {
      const double r = std::max(c.markers[m].residual_mm, 5.0);
      sum += c.markers[m].offset_mm / (r * r), wsum += 1 / (r * r);
      best_residual = std::min(best_residual, r);
    }
    p.offset_mm = sum / wsum;
    if (measured) {
      p.sigma_mm = measured->sigma_mm;
    } else {
      Vec3 sq = Vec3::Constant(pop.prior_sigma_mm * pop.prior_sigma_mm);
      for (const auto& c : cals) sq += (c.markers[m].offset_mm - p.offset_mm).cwiseAbs2();
      p.sigma_mm = (sq / static_cast<double>(cals.size())).cwiseSqrt();
    }
    if (best_residual > pop.unreliable_residual_mm) p.sigma_mm = p.sigma_mm.cwiseMax(best_residual);
    p.residual_mm = best_residual;
    model.markers.push_back(p);
  }
  return model;
}

}  // namespace usolver::motion
