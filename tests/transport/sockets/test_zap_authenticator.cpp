// CURVE on loopback TCP, both directions of usolver-live: as a publisher, an unauthenticated
// subscriber gets nothing; as a subscriber, an unauthenticated publisher injects nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>
#include <unistd.h>
#include <zmq.hpp>

#include "usolver/core/errors.hpp"
#include "usolver/transport/curve_keys.hpp"
#include "usolver/transport/publisher.hpp"
#include "usolver/transport/subscriber.hpp"
#include "usolver/transport/zap_authenticator.hpp"

using namespace usolver;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

struct Keys {
  fs::path dir = fs::temp_directory_path() / ("usolver-zap-" + std::to_string(::getpid()));
  CurveKeyPair server = generate_curve_key_pair(), client = generate_curve_key_pair(), stranger = generate_curve_key_pair();
  Keys() {
    fs::remove_all(dir);
    fs::create_directories(dir / "clients");
    save_curve_key_files((dir / "clients").string(), "receiver", client);
  }
  ~Keys() { fs::remove_all(dir); }
  std::string clients() const { return (dir / "clients").string(); }
};

// Sends `topic` once every 10 ms for `duration` and says whether `sub` received any of it.
bool reaches(Publisher& pub, Subscriber& sub, std::chrono::milliseconds duration) {
  const std::uint8_t payload[] = {7};
  ReceivedMessage m;
  for (auto t = 0ms; t < duration; t += 10ms) {
    pub.send("pose/a", {payload, 1});
    if (sub.receive(m, 10ms)) return true;
  }
  return false;
}

// The keys, a server's context with its authenticator, and a client's context.
struct CurveOnLoopback : ::testing::Test {
  const Keys k;
  zmq::context_t server_ctx{1}, client_ctx{1};
  ZapAuthenticator auth{server_ctx, k.clients()};
};

}  // namespace

TEST_F(CurveOnLoopback, APublishingServerReachesAdmittedClientsOnly) {
  Publisher pub(server_ctx, "tcp://127.0.0.1:*", SocketSecurity::curve_server(k.server));
  Subscriber admitted(client_ctx, pub.endpoint(), {"pose/"}, SocketSecurity::curve_client(k.client, k.server.public_key));
  EXPECT_TRUE(reaches(pub, admitted, 3000ms));
  EXPECT_GE(auth.accepted(), 1u);

  Subscriber stranger(client_ctx, pub.endpoint(), {"pose/"}, SocketSecurity::curve_client(k.stranger, k.server.public_key));
  Subscriber plain(client_ctx, pub.endpoint(), {"pose/"});
  const auto wrong_server = generate_curve_key_pair();
  Subscriber misled(client_ctx, pub.endpoint(), {"pose/"}, SocketSecurity::curve_client(k.client, wrong_server.public_key));
  EXPECT_FALSE(reaches(pub, stranger, 500ms));
  EXPECT_FALSE(reaches(pub, plain, 300ms));
  EXPECT_FALSE(reaches(pub, misled, 300ms));
  EXPECT_GE(auth.refused(), 1u);
}

TEST_F(CurveOnLoopback, ASubscribingServerTakesNothingFromStrangers) {
  Publisher stranger(client_ctx, "tcp://127.0.0.1:*", SocketSecurity::curve_client(k.stranger, k.server.public_key));
  Publisher plain(client_ctx, "tcp://127.0.0.1:*");
  Subscriber from_stranger(server_ctx, stranger.endpoint(), {""}, SocketSecurity::curve_server(k.server));
  Subscriber from_plain(server_ctx, plain.endpoint(), {""}, SocketSecurity::curve_server(k.server));
  EXPECT_FALSE(reaches(stranger, from_stranger, 500ms));
  EXPECT_FALSE(reaches(plain, from_plain, 300ms));

  Publisher source(client_ctx, "tcp://127.0.0.1:*", SocketSecurity::curve_client(k.client, k.server.public_key));
  Subscriber from_source(server_ctx, source.endpoint(), {""}, SocketSecurity::curve_server(k.server));
  EXPECT_TRUE(reaches(source, from_source, 3000ms));
}

TEST_F(CurveOnLoopback, AKeyAddedLaterIsAdmittedWithoutARestart) {
  Publisher pub(server_ctx, "tcp://127.0.0.1:*", SocketSecurity::curve_server(k.server));
  {
    Subscriber newcomer(client_ctx, pub.endpoint(), {"pose/"}, SocketSecurity::curve_client(k.stranger, k.server.public_key));
    EXPECT_FALSE(reaches(pub, newcomer, 300ms));
  }
  save_curve_key_files(k.clients(), "newcomer", k.stranger);
  // ZeroMQ never retries a refused handshake; the client's next connection is admitted.
  Subscriber newcomer(client_ctx, pub.endpoint(), {"pose/"}, SocketSecurity::curve_client(k.stranger, k.server.public_key));
  EXPECT_TRUE(reaches(pub, newcomer, 3000ms));
}

// What usolver-live's and usolver-proxy's socket owners do: once a key is revoked, make the
// CURVE server socket again. True when the revocation was seen within `patience`.
template <typename Remake>
bool remade_on_revocation(const ZapAuthenticator& auth, std::uint64_t before, Remake remake,
                          std::chrono::milliseconds patience = 2000ms) {
  for (auto t = 0ms; t < patience; t += 20ms) {
    if (auth.revocations() != before) {
      remake();
      return true;
    }
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

void drain(Subscriber& sub) {
  ReceivedMessage m;
  while (sub.receive(m, 50ms)) {
  }
}

// Issue 30, finding 2: removing a receiver's key did nothing (it kept receiving to the end, and
// was admitted again 4 s and 30 s later). Now its session ends within 2 s and it stays refused,
// while a receiver still admitted is served again at once.
TEST_F(CurveOnLoopback, ARevokedReceiverIsCutOffAndRefusedWhileOthersStay) {
  save_curve_key_files(k.clients(), "kept", k.stranger);
  Publisher pub(server_ctx, "tcp://127.0.0.1:*", SocketSecurity::curve_server(k.server));
  Subscriber revoked(client_ctx, pub.endpoint(), {"pose/"}, SocketSecurity::curve_client(k.client, k.server.public_key));
  Subscriber kept(client_ctx, pub.endpoint(), {"pose/"}, SocketSecurity::curve_client(k.stranger, k.server.public_key));
  ASSERT_TRUE(reaches(pub, revoked, 3000ms));
  ASSERT_TRUE(reaches(pub, kept, 3000ms));
  const auto before = auth.revocations();
  fs::remove(k.dir / "clients" / "receiver.key");
  ASSERT_TRUE(remade_on_revocation(auth, before, [&] { pub.reopen(); })) << "no revocation within 2 s";
  drain(revoked);
  EXPECT_FALSE(reaches(pub, revoked, 1500ms)) << "the revoked receiver still gets poses";
  EXPECT_TRUE(reaches(pub, kept, 3000ms)) << "the admitted receiver did not come back";
}

// A removed source stopped injecting only at a restart; a key edited in place was never noticed.
TEST_F(CurveOnLoopback, ASourceWhoseKeyFileChangedInPlaceIsCutOff) {
  Publisher source(client_ctx, "tcp://127.0.0.1:*", SocketSecurity::curve_client(k.client, k.server.public_key));
  Subscriber from_source(server_ctx, source.endpoint(), {""}, SocketSecurity::curve_server(k.server));
  ASSERT_TRUE(reaches(source, from_source, 3000ms));
  const auto before = auth.revocations();
  {
    std::ofstream in_place(k.dir / "clients" / "receiver.key", std::ios::trunc);  // same file, another key
    in_place << "public-key = \"" << k.stranger.public_key << "\"\n";
  }
  ASSERT_TRUE(remade_on_revocation(auth, before, [&] { from_source.reconnect(); })) << "no revocation within 2 s";
  drain(from_source);
  EXPECT_FALSE(reaches(source, from_source, 1500ms)) << "the revoked source still injects frames";
}

TEST(ZapAuthenticator, OneHandlerPerContextAndADirectoryIsRequired) {
  const Keys k;
  zmq::context_t ctx(1);
  EXPECT_THROW(ZapAuthenticator(ctx, (k.dir / "absent").string()), BadInputError);
  ZapAuthenticator first(ctx, k.clients());
  EXPECT_THROW(ZapAuthenticator(ctx, k.clients()), BindError);
}
