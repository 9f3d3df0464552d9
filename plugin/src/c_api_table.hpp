#pragma once
// Between the library's two halves: c_api_entry.cpp (built for the baseline x86-64) chooses the
// table, c_api.cpp (built for the project's instruction set) implements the working one.
#include "usolver.h"

namespace usolver::c_abi {

/// The working table; only to be returned where missing_cpu_features() is "".
const usolver_api* working_api();

/// usolver_options' defaults, for both tables.
void default_options(usolver_options* out);

}  // namespace usolver::c_abi
