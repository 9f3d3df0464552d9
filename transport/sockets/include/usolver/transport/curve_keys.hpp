#pragma once
#include <string>
#include <vector>

namespace usolver {

/// A CURVE key pair as Z85 text, 40 characters each (the form zmq_curve_keypair writes).
/// `secret_key` is empty where only the public half is known (a peer's key).
struct CurveKeyPair {
  std::string public_key;
  std::string secret_key;
};

/// Key files are read only when they are regular files of at most this many bytes: a FIFO, a
/// device or a huge file never blocks or fills a reader.
inline constexpr long max_key_file_bytes = 64 * 1024;

/// Throws std::runtime_error saying so where libzmq was built without CURVE (libsodium).
void require_curve();

/// A fresh key pair; throws std::runtime_error where libzmq was built without CURVE.
CurveKeyPair generate_curve_key_pair();

/// Reads a key file: `public-key = "..."` and `secret-key = "..."` lines, '#' comments (the
/// CZMQ certificate form, so zcert files work too). A secret key without its public half gets the
/// public half derived. Throws BadInputError naming the file and what was wrong, also when the
/// file holds a secret key that other users may read or write (the message says how to fix it).
CurveKeyPair load_curve_key_file(const std::string& path);

/// Writes DIR/NAME.key_secret (both halves, created 0600 with O_EXCL | O_NOFOLLOW, so no other
/// user ever sees it and no planted link redirects it) and DIR/NAME.key (the public half, to hand
/// to peers). `replace`: an existing pair of that name is removed first (a link itself, never its
/// target). Throws BadInputError when a file exists (without `replace`), is a link, or cannot be
/// written; nothing half-written is left behind.
void save_curve_key_files(const std::string& dir, const std::string& name, const CurveKeyPair& keys, bool replace = false);

/// The sorted public keys of every `*.key` file in `dir` (a directory of admitted clients). A
/// file that cannot be used (malformed, not a regular file, too big) is skipped and described in
/// `problems` when given; at most 4,096 entries are looked at. Throws BadInputError only if `dir`
/// is not a readable directory.
std::vector<std::string> load_allowed_curve_keys(const std::string& dir, std::vector<std::string>* problems = nullptr);

}  // namespace usolver
