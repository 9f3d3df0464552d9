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
/// rate-limited). The directory is read again every second (files edited in place included): a
/// key added admits that client's next connection (ZeroMQ does not retry a refused handshake: the
/// client reconnects); a key removed or changed is refused from then on and moves revocations(),
/// which tells the owners of the context's CURVE server sockets to make them again, so the revoked
/// peer's sessions end (ZeroMQ cannot drop one peer of a socket; the admitted ones reconnect and
/// authenticate again within about 100 ms). A file that cannot be used is skipped with a warning.
/// A thread owns its socket; make it before the context's CURVE server sockets and destroy it
/// before the context. Move-only.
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
  /// How many times a key admitted before left the directory (or changed); any thread may read it.
  std::uint64_t revocations() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
