#pragma once
#include <string>

#include "usolver/transport/curve_keys.hpp"

namespace zmq {
class socket_t;
}

namespace usolver {

/// How a socket authenticates its peers. Loopback needs nothing (the default). On a stage
/// network, usolver-live is the CURVE server of both its sockets; capture sources and receivers are
/// CURVE clients that trust the server's public key and are admitted by a ZapAuthenticator.
/// The role does not depend on which side binds.
struct SocketSecurity {
  enum class Role { none, curve_server, curve_client };
  Role role = Role::none;
  CurveKeyPair own;               ///< this side's key pair, secret half included
  std::string server_public_key;  ///< curve_client: the server it trusts (Z85)

  static SocketSecurity curve_server(CurveKeyPair own) { return {Role::curve_server, std::move(own), {}}; }
  static SocketSecurity curve_client(CurveKeyPair own, std::string server_public_key) {
    return {Role::curve_client, std::move(own), std::move(server_public_key)};
  }
};

/// Sets a socket's CURVE options for `security` (nothing for Role::none); call it before the
/// socket binds or connects. Throws std::runtime_error where libzmq lacks CURVE or the secret
/// key is missing.
void apply_security(zmq::socket_t& socket, const SocketSecurity& security);

}  // namespace usolver
