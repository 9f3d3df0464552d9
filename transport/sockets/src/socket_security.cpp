#include "usolver/transport/socket_security.hpp"

#include "usolver/transport/curve_keys.hpp"

#include <stdexcept>
#include <zmq.hpp>

namespace usolver {

void apply_security(zmq::socket_t& s, const SocketSecurity& security) {
  if (security.role == SocketSecurity::Role::none) return;
  require_curve();
  if (security.own.secret_key.empty()) throw std::runtime_error("CURVE needs this side's secret key (a .key_secret file)");
  s.set(zmq::sockopt::curve_publickey, security.own.public_key);
  s.set(zmq::sockopt::curve_secretkey, security.own.secret_key);
  if (security.role == SocketSecurity::Role::curve_server) {
    s.set(zmq::sockopt::curve_server, 1);
    s.set(zmq::sockopt::zap_domain, "usolver");
  } else {
    s.set(zmq::sockopt::curve_serverkey, security.server_public_key);
  }
}

}  // namespace usolver
