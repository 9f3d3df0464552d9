#include "usolver/network/installed_layouts.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "usolver/core/data_dir.hpp"

namespace usolver::network {
namespace {

std::map<std::string, std::string> scan() {
  namespace fs = std::filesystem;
  std::map<std::string, std::string> layouts;
  auto add = [&](const fs::path& file) {
    try {
      std::ifstream in(file);
      const auto j = nlohmann::json::parse(in);
      if (j.is_object() && j.contains("name") && j.contains("skeleton") && j.contains("markers"))
        layouts.emplace(j.at("name").get<std::string>(), j.at("skeleton").get<std::string>());
    } catch (const std::exception&) {  // not a layout; the tools that read it say what is wrong
    }
  };
  try {
    const fs::path profiles = data_path("profiles");
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(profiles, ec))
      if (const auto n = e.path().filename().string(); n.size() > 12 && n.compare(n.size() - 12, 12, "_layout.json") == 0) add(e.path());
    for (const auto& e : fs::directory_iterator(profiles / "layouts", ec))
      if (e.path().extension() == ".json") add(e.path());
  } catch (const std::exception&) {  // no data folder: no layouts
  }
  return layouts;
}

}  // namespace

const std::map<std::string, std::string>& installed_layouts() {
  static const std::map<std::string, std::string> layouts = scan();
  return layouts;
}

}  // namespace usolver::network
