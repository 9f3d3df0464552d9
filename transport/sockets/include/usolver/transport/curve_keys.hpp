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

/// A fresh key pair; throws std::runtime_error where libzmq was built without CURVE.
CurveKeyPair generate_curve_key_pair();

/// Reads a key file: `public-key = "..."` and `secret-key = "..."` lines, '#' comments (the
/// CZMQ certificate form, so zcert files work too). A secret key without its public half gets the
/// public half derived. Throws BadInputError naming the file and what was wrong.
CurveKeyPair load_curve_key_file(const std::string& path);

/// Writes DIR/NAME.key (the public half, to hand to peers) and DIR/NAME.key_secret (both halves,
/// readable by its owner only). Throws BadInputError if DIR cannot be written.
void save_curve_key_files(const std::string& dir, const std::string& name, const CurveKeyPair& keys);

/// The public keys of every `*.key` file in `dir` (a directory of admitted clients).
/// Throws BadInputError if `dir` is not a readable directory or a file in it is malformed.
std::vector<std::string> load_allowed_curve_keys(const std::string& dir);

}  // namespace usolver
