#include "usolver/transport/curve_keys.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "usolver/core/errors.hpp"
#include "usolver/core/printable.hpp"

namespace usolver {

void require_curve() {
  if (!zmq_has("curve")) throw std::runtime_error("this libzmq was built without CURVE (libsodium); security is unavailable");
}

namespace {

constexpr std::size_t z85_key_chars = 40;  // 32 bytes
constexpr int max_directory_entries = 4096;

bool is_z85_key(const std::string& text) {
  std::uint8_t bytes[32];
  return text.size() == z85_key_chars && zmq_z85_decode(bytes, text.c_str()) != nullptr;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::string os_error(const std::string& path, const char* what) { return path + ": " + what + ": " + std::strerror(errno); }

// A descriptor closed on every path out.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The file's text and mode. Opened non-blocking, so a FIFO cannot hang the reader; checked with
// fstat on what was opened, so nothing can be swapped in between the check and the read.
std::string read_small_file(const std::string& path, mode_t& mode) {
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC)};
  if (f.fd < 0) throw BadInputError(os_error(path, "cannot read the key file"));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw BadInputError(os_error(path, "cannot read the key file"));
  if (!S_ISREG(st.st_mode)) throw BadInputError(path + ": expected a regular key file, got " + kind_of(st.st_mode));
  if (st.st_size > max_key_file_bytes)
    throw BadInputError(path + ": expected a key file of at most " + std::to_string(max_key_file_bytes) + " bytes, got " +
                        std::to_string(st.st_size));
  mode = st.st_mode;
  std::string text(static_cast<std::size_t>(max_key_file_bytes) + 1, '\0');
  std::size_t got = 0;
  for (;;) {
    const ssize_t n = ::read(f.fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw BadInputError(os_error(path, "cannot read the key file"));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
    if (got > static_cast<std::size_t>(max_key_file_bytes))
      throw BadInputError(path + ": expected a key file of at most " + std::to_string(max_key_file_bytes) + " bytes, got more");
  }
  text.resize(got);
  return text;
}

std::string octal_mode(mode_t mode) {
  std::ostringstream s;
  s << '0' << std::oct << (mode & 0777);
  return s.str();
}

bool is_link(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
}

bool exists_as_anything(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

// Creates `path` with `mode` from the first byte on: O_EXCL fails on anything already there (a
// link included, dangling or not) and O_NOFOLLOW makes sure no link is ever followed.
void write_new_file(const std::string& path, const std::string& text, mode_t mode) {
  Fd f{::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode)};
  if (f.fd < 0) throw BadInputError(os_error(path, "cannot create"));
  auto fail = [&](const char* what) {
    const std::string message = os_error(path, what);
    ::unlink(path.c_str());
    throw BadInputError(message);
  };
  if (::fchmod(f.fd, mode) != 0) fail("cannot set its mode");  // exactly `mode`, whatever the umask
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(f.fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot write");
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(f.fd) != 0) fail("cannot write");
  const int fd = f.fd;
  f.fd = -1;
  if (::close(fd) != 0) fail("cannot write");
}

}  // namespace

CurveKeyPair generate_curve_key_pair() {
  require_curve();
  char pub[z85_key_chars + 1], sec[z85_key_chars + 1];
  if (zmq_curve_keypair(pub, sec) != 0) throw std::runtime_error(std::string("zmq_curve_keypair: ") + zmq_strerror(zmq_errno()));
  return {pub, sec};
}

CurveKeyPair load_curve_key_file(const std::string& path) {
  mode_t mode = 0;
  std::istringstream in(read_small_file(path, mode));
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
    if (mode & (S_IRWXG | S_IRWXO))
      throw BadInputError(path + ": holds a secret key that other users can read or write (mode " + octal_mode(mode) +
                          "); make it the owner's alone with 'chmod 600 " + path + "', or make a new pair with usolver-keygen");
    require_curve();
    char derived[z85_key_chars + 1];
    if (zmq_curve_public(derived, keys.secret_key.c_str()) != 0) throw BadInputError(path + ": unusable secret-key");
    if (keys.public_key.empty()) keys.public_key = derived;
    if (keys.public_key != derived) throw BadInputError(path + ": its public-key is not the public half of its secret-key");
  }
  return keys;
}

void save_curve_key_files(const std::string& dir, const std::string& name, const CurveKeyPair& keys, bool replace) {
  const std::string base = (std::filesystem::path(dir) / name).string();
  const std::string public_path = base + ".key", secret_path = base + ".key_secret";
  for (const auto& p : {secret_path, public_path}) {
    if (is_link(p)) throw BadInputError(p + ": is a symbolic link; refusing to write a key through it (remove the link)");
    if (!exists_as_anything(p)) continue;
    if (!replace) throw BadInputError(p + ": exists; --force replaces it (and every peer must get the new public key)");
    if (::unlink(p.c_str()) != 0) throw BadInputError(os_error(p, "cannot remove the old key"));
  }
  const std::string head = "#   usolver CURVE key '" + name + "'";
  const std::string public_line = "curve\n    public-key = \"" + keys.public_key + "\"\n";
  write_new_file(secret_path, head + ": SECRET, keep it on this machine\n" + public_line + "    secret-key = \"" + keys.secret_key + "\"\n",
                 S_IRUSR | S_IWUSR);
  try {
    write_new_file(public_path, head + ": public, hand it to peers\n" + public_line, S_IRUSR | S_IWUSR | S_IRGRP | S_IROTH);
  } catch (...) {
    ::unlink(secret_path.c_str());  // a pair or nothing
    throw;
  }
}

std::vector<std::string> load_allowed_curve_keys(const std::string& dir, std::vector<std::string>* problems) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw BadInputError(dir + ": expected a directory of client *.key files");
  std::filesystem::directory_iterator it(dir, ec);
  if (ec) throw BadInputError(dir + ": cannot list: " + ec.message());
  std::vector<std::string> keys;
  int entries = 0;
  for (; it != std::filesystem::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (++entries > max_directory_entries) {
      if (problems) problems->push_back(dir + ": more than " + std::to_string(max_directory_entries) + " entries; the rest are not read");
      break;
    }
    if (it->path().extension() != ".key") continue;
    try {
      keys.push_back(load_curve_key_file(it->path().string()).public_key);
    } catch (const BadInputError& e) {
      if (problems) problems->push_back(e.what());
    }
  }
  if (ec && problems) problems->push_back(dir + ": cannot list all of it: " + ec.message());
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

}  // namespace usolver
