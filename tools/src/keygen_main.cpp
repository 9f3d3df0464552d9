// usolver-keygen: a CURVE key pair for usolver-live, a capture source or a receiver.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

#include "usolver/tools/tool_main.hpp"
#include "usolver/transport/curve_keys.hpp"

int main(int argc, char** argv) {
  using namespace usolver;
  CLI::App app{"Writes a CURVE key pair: DIR/NAME.key (public: put it in the server's --curve-clients directory, or give "
               "it to clients as --curve-server) and DIR/NAME.key_secret (this side's --curve-key; keep it here).",
               "usolver-keygen"};
  std::string name, dir = ".";
  bool force = false;
  app.add_option("name", name, "key name, e.g. stage-live or unreal-1")->required()->check([](const std::string& n) {
    return n.empty() || n.find('/') != std::string::npos || n[0] == '.' ? "expected a file name without '/', got '" + n + "'"
                                                                        : std::string();
  });
  app.add_option("-o,--dir", dir, "directory to write into")->check(CLI::ExistingDirectory)->capture_default_str();
  app.add_flag("--force", force, "overwrite an existing key of that name");
  return tool_main(app, argc, argv, [&] {
    const auto base = std::filesystem::path(dir) / name;
    const auto keys = generate_curve_key_pair();
    save_curve_key_files(dir, name, keys, force);  // refuses links; the secret is 0600 from its first byte
    spdlog::info("wrote {0}.key (public) and {0}.key_secret (secret, owner-only)", base.string());
    std::printf("%s\n", keys.public_key.c_str());
    return exit_ok;
  });
}
