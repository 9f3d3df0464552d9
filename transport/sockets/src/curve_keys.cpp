#include "usolver/transport/curve_keys.hpp"

#include <sys/stat.h>
#include <zmq.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "usolver/core/errors.hpp"
#include "usolver/core/printable.hpp"

namespace usolver {
namespace {

constexpr std::size_t z85_key_chars = 40;  // 32 bytes

void require_curve() {
  if (!zmq_has("curve")) throw std::runtime_error("this libzmq was built without CURVE (libsodium); security is unavailable");
}

bool is_z85_key(const std::string& text) {
  std::uint8_t bytes[32];
  return text.size() == z85_key_chars && zmq_z85_decode(bytes, text.c_str()) != nullptr;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

}  // namespace

CurveKeyPair generate_curve_key_pair() {
  require_curve();
  char pub[z85_key_chars + 1], sec[z85_key_chars + 1];
  if (zmq_curve_keypair(pub, sec) != 0) throw std::runtime_error(std::string("zmq_curve_keypair: ") + zmq_strerror(zmq_errno()));
  return {pub, sec};
}

CurveKeyPair load_curve_key_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInputError(path + ": cannot read the key file");
  CurveKeyPair keys;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    line = trim(line);
    // Z85 uses '#' and '=' too: only whole lines are comments, and the first '=' ends the name.
    const auto eq = line.find('=');
    if (line.empty() || line[0] == '#' || eq == std::string::npos) continue;  // section names, zcert metadata
    const std::string name = trim(line.substr(0, eq));
    std::string value = trim(line.substr(eq + 1));
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
    if (name != "public-key" && name != "secret-key") continue;
    if (!is_z85_key(value))
      throw BadInputError(path + ":" + std::to_string(number) + ": expected a 40-character Z85 " + name + ", got '" +
                          printable(value) + "'");
    (name == "public-key" ? keys.public_key : keys.secret_key) = value;
  }
  if (keys.public_key.empty() && keys.secret_key.empty())
    throw BadInputError(path + ": expected a public-key or secret-key line, got none");
  if (!keys.secret_key.empty()) {
    require_curve();
    char derived[z85_key_chars + 1];
    if (zmq_curve_public(derived, keys.secret_key.c_str()) != 0) throw BadInputError(path + ": unusable secret-key");
    if (keys.public_key.empty()) keys.public_key = derived;
    if (keys.public_key != derived) throw BadInputError(path + ": its public-key is not the public half of its secret-key");
  }
  return keys;
}

void save_curve_key_files(const std::string& dir, const std::string& name, const CurveKeyPair& keys) {
  const auto base = std::filesystem::path(dir) / name;
  auto write = [&](const std::filesystem::path& p, bool secret) {
    std::ofstream out(p);
    if (!out) throw BadInputError(p.string() + ": cannot write");
    if (secret) ::chmod(p.c_str(), S_IRUSR | S_IWUSR);  // before the secret is in it
    out << "#   usolver CURVE key '" << name << "'" << (secret ? ": SECRET, keep it on this machine" : ": public, hand it to peers")
        << "\ncurve\n    public-key = \"" << keys.public_key << "\"\n";
    if (secret) out << "    secret-key = \"" << keys.secret_key << "\"\n";
    if (!out.flush()) throw BadInputError(p.string() + ": cannot write");
  };
  write(base.string() + ".key", false);
  write(base.string() + ".key_secret", true);
}

std::vector<std::string> load_allowed_curve_keys(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw BadInputError(dir + ": expected a directory of client *.key files");
  std::vector<std::string> keys;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.path().extension() == ".key") keys.push_back(load_curve_key_file(entry.path().string()).public_key);
  if (ec) throw BadInputError(dir + ": cannot list: " + ec.message());
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace usolver
