#pragma once
// The one reader of an [x, y, z] array in the project's JSON files (layouts, population spreads,
// actors, marker profiles), with one wording for what is wrong.
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "usolver/motion/rotation.hpp"

namespace usolver::motion {

/// `v` as a vector: an array of three finite numbers. Throws BadInputError "WHAT: expected [x, y,
/// z] (three finite numbers), got ..." naming what it got.
Vec3 read_vec3(const nlohmann::json& v, const std::string& what);

}  // namespace usolver::motion
