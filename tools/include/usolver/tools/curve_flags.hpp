#pragma once
// The CURVE flags every tool on the wire shares, read into a SocketSecurity.
#include <CLI/CLI.hpp>
#include <string>

#include "usolver/core/errors.hpp"
#include "usolver/transport/curve_keys.hpp"
#include "usolver/transport/socket_security.hpp"

namespace usolver {

/// --curve-key FILE (this side's key pair, a .key_secret file from usolver-keygen) and either
/// --curve-server FILE (a client: the server's public .key) or, for usolver-live,
/// --curve-clients DIR (the server: admitted clients' public .key files).
struct CurveFlags {
  std::string key_file, server_file, clients_dir;

  void add_client_flags(CLI::App& app) {
    auto* key = app.add_option("--curve-key", key_file, "CURVE: this side's key pair (NAME.key_secret from usolver-keygen); "
                               "needs --curve-server")->check(CLI::ExistingFile);
    auto* server = app.add_option("--curve-server", server_file, "CURVE: the public key (NAME.key) of the usolver-live it trusts")
                       ->check(CLI::ExistingFile);
    key->needs(server);
    server->needs(key);
  }
  void add_server_flags(CLI::App& app) {
    auto* key = app.add_option("--curve-key", key_file, "CURVE for both sockets: this server's key pair (NAME.key_secret from "
                               "usolver-keygen); needs --curve-clients")->check(CLI::ExistingFile);
    auto* clients = app.add_option("--curve-clients", clients_dir, "CURVE: directory of the admitted clients' public keys (*.key); "
                                   "capture sources and receivers alike")->check(CLI::ExistingDirectory);
    key->needs(clients);
    clients->needs(key);
  }

  /// None where no flag was given. Throws BadInputError for an unreadable or malformed key file.
  SocketSecurity security() const {
    if (key_file.empty()) return {};
    auto own = load_curve_key_file(key_file);
    if (own.secret_key.empty()) throw BadInputError(key_file + ": expected this side's secret key (a .key_secret file), got a public key only");
    if (!clients_dir.empty()) return SocketSecurity::curve_server(std::move(own));
    return SocketSecurity::curve_client(std::move(own), load_curve_key_file(server_file).public_key);
  }
};

}  // namespace usolver
