#include "usolver/motion/json_vec3.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "usolver/core/errors.hpp"

namespace usolver::motion {

Vec3 read_vec3(const nlohmann::json& v, const std::string& what) {
  const auto wrong = [&](const std::string& got) { return BadInputError(what + ": expected [x, y, z] (three finite numbers), got " + got); };
  if (!v.is_array()) throw wrong(std::string(v.type_name()));
  if (v.size() != 3) throw wrong(std::to_string(v.size()) + " numbers");
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    if (!v[k].is_number() || !std::isfinite(v[k].get<double>())) throw wrong(v.dump());
    out[k] = v[k].get<double>();
  }
  return out;
}

}  // namespace usolver::motion
