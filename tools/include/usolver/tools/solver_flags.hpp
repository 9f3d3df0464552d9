#pragma once
// The solver flags usolver-solve, usolver-eval and usolver-compare share, with one wording.
#include <CLI/CLI.hpp>

namespace usolver {

/// --refine: a network's frames refined against the markers on the actor's body.
inline CLI::Option* add_refine_flag(CLI::App& app, bool& refine) {
  return app.add_flag("--refine", refine, "networks: refine each solved frame against the markers with the actor's body (a few robust "
                      "Gauss-Newton steps that keep the network's rotations where the markers say nothing)");
}

/// --free-joints: score a network's own joints instead of its published rigid pose.
inline CLI::Option* add_free_joints_flag(CLI::App& app, bool& free_joints) {
  return app.add_flag("--free-joints", free_joints, "for comparison: score the networks' own joints (free points, what usolver "
                      "published before one rigid skeleton out) instead of the published rigid pose");
}

}  // namespace usolver
