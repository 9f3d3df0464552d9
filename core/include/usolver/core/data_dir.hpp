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

/// The developer tools' training and test data (../shared/data), found at run time:
/// $USOLVER_SHARED_DIR/data when the variable is set, else the first `shared/data` beside an
/// ancestor of binary_dir() (a build tree at <repo>/build/bin finds <repo>/../shared/data), up to
/// four levels; if none exists, the one beside the source tree's place, for the error to name.
std::string shared_data_dir();

/// What a tool's --help says of its --data default, in the order shared_data_dir() looks.
inline constexpr const char* kSharedDataHelp =
    "the shared data folder (default: $USOLVER_SHARED_DIR/data, else ../shared/data found beside the build tree this "
    "binary runs from)";

}  // namespace usolver
