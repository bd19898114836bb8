// Server::Start's refusals: each is a Status naming the option, file or port, and
// nothing is left listening. Only 127.0.0.1, port 0 (any free port).
#include "rover/live/server.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rover::live {
namespace {

ServerOptions Loopback() {
  ServerOptions options;
  options.address = "127.0.0.1";
  options.port = 0;
  return options;
}

TEST(ServerStart, StartsOnAFreePortAndStops) {
  auto server = Server::Start(Loopback(), nullptr);
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  EXPECT_NE((*server)->port(), 0);
  EXPECT_FALSE((*server)->tls());
  (*server)->Stop();
}

TEST(ServerStart, BadOptionsAreInvalidArguments) {
  ServerOptions state = Loopback();
  state.allow_publish = {"rt/rover/state"};
  const auto not_publishable = Server::Start(state, nullptr);
  ASSERT_FALSE(not_publishable.ok());
  EXPECT_EQ(not_publishable.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(
      not_publishable.status().message(),
      "--allow-publish rt/rover/state: clients may only publish on rt/cmd_vel, rt/rover/cmd, rt/rover/estop");

  ServerOptions no_clients = Loopback();
  no_clients.max_clients = 0;
  const auto zero = Server::Start(no_clients, nullptr);
  ASSERT_FALSE(zero.ok());
  EXPECT_EQ(zero.status().message(), "--max-clients must be at least 1");

  ServerOptions half_tls = Loopback();
  half_tls.tls_cert_path = "/nonexistent/cert.pem";
  const auto no_key = Server::Start(half_tls, nullptr);
  ASSERT_FALSE(no_key.ok());
  EXPECT_EQ(no_key.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(no_key.status().message(), "TLS needs both --tls-cert and --tls-key");

  ServerOptions bad_address = Loopback();
  bad_address.address = "127.0.0.300";
  const auto unparsable = Server::Start(bad_address, nullptr);
  ASSERT_FALSE(unparsable.ok());
  EXPECT_EQ(unparsable.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(unparsable.status().message().rfind("invalid --address '127.0.0.300': ", 0), 0u)
      << unparsable.status().message();
}

TEST(ServerStart, AnUnreadableCertificateNamesTheFile) {
  ServerOptions tls = Loopback();
  tls.tls_cert_path = "/nonexistent/cert.pem";
  tls.tls_key_path = "/nonexistent/key.pem";
  const auto started = Server::Start(tls, nullptr);
  ASSERT_FALSE(started.ok());
  EXPECT_EQ(started.status().code(), StatusCode::kPermissionDenied);
  EXPECT_EQ(started.status().message().rfind("cannot load the TLS certificate /nonexistent/cert.pem: ", 0),
            0u)
      << started.status().message();
}

TEST(ServerStart, APortInUseIsUnavailable) {
  auto first = Server::Start(Loopback(), nullptr);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  ServerOptions same = Loopback();
  same.port = (*first)->port();
  const auto second = Server::Start(same, nullptr);
  ASSERT_FALSE(second.ok()) << "two servers listen on port " << same.port;
  EXPECT_EQ(second.status().code(), StatusCode::kUnavailable);
  EXPECT_EQ(
      second.status().message().rfind("cannot listen on 127.0.0.1:" + std::to_string(same.port) + ": ", 0),
      0u)
      << second.status().message();
  (*first)->Stop();
}

}  // namespace
}  // namespace rover::live
