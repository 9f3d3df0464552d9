#pragma once
#include <map>
#include <string>

namespace usolver::network {

/// The marker layouts this installation holds, by name, each with the skeleton profile it is
/// built on: data_dir()/profiles/*_layout.json and data_dir()/profiles/layouts/*.json. A model
/// names one of them; add a layout file there to use a model trained on another. Read once per
/// process; empty where the data folder has none.
const std::map<std::string, std::string>& installed_layouts();

}  // namespace usolver::network
