#pragma once
#include <cstdint>
#include <memory>
#include <string>

namespace zmq {
class context_t;
}

namespace usolver {

/// ZeroMQ's authentication handler (ZAP, RFC 27) for one context: admits CURVE clients whose
/// public key is in a `*.key` file of `client_keys_dir`, refuses every other peer (logged,
/// rate-limited). A key file added to the directory later admits that client's next connection
/// without a restart (ZeroMQ does not retry a refused handshake: the client reconnects). A thread
/// owns its socket; make it before the context's CURVE server
/// sockets and destroy it before the context. Move-only.
class ZapAuthenticator {
 public:
  /// Reads the directory and starts the handler; throws BadInputError for an unreadable
  /// directory, BindError if the context already has a handler.
  ZapAuthenticator(zmq::context_t& context, std::string client_keys_dir);
  ~ZapAuthenticator();
  ZapAuthenticator(ZapAuthenticator&&) noexcept;
  ZapAuthenticator& operator=(ZapAuthenticator&&) noexcept;

  std::uint64_t accepted() const noexcept;  ///< handshakes admitted so far
  std::uint64_t refused() const noexcept;   ///< handshakes refused so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
