#pragma once
// Where the shipped models, profiles and demo capture are found at run time.
#include <string>

namespace usolver {

/// The folder holding models/, profiles/ and data/: $USOLVER_DATA_DIR when set, else
/// share/usolver beside the folder of the binary that holds this code (bin/ of a tool, lib/ of
/// libusolver.so), the same rule in the build tree and in any install prefix, moved or not.
/// Never a path compiled in from the source tree.
std::string data_dir();

/// The folder of the executable or shared library that holds this code (build/bin, P/lib, ...).
std::string binary_dir();

/// data_dir() + "/" + relative, e.g. data_path("models/usolver-cmu41.safetensors").
std::string data_path(const std::string& relative);

}  // namespace usolver
