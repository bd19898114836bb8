// Who may open the live server: the token and Origin checks as pure functions, then
// through a real server on 127.0.0.1 with a real WebSocket client (websocketpp), which
// sees the HTTP status of every refusal before any upgrade.
#include "rover/live/access.hpp"

#include <gtest/gtest.h>

// Standalone asio, as the server (no Boost).
#define ASIO_STANDALONE 1
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <string>
#include <vector>

#include "rover/live/protocol.hpp"
#include "rover/live/server.hpp"

namespace rover::live {
namespace {

TEST(Access, TheTokenComesFromTheQueryOrABearerHeader) {
  EXPECT_EQ(QueryParameter("/?token=abc", "token"), "abc");
  EXPECT_EQ(QueryParameter("/live?x=1&token=a%2Fb&y=2", "token"), "a/b");
  EXPECT_EQ(QueryParameter("/?tokens=abc", "token"), "");
  EXPECT_EQ(QueryParameter("/", "token"), "");
  const AccessPolicy policy{"s3cret", {}};
  EXPECT_TRUE(CheckHandshake(policy, {"/?token=s3cret", "", ""}).allowed());
  EXPECT_TRUE(CheckHandshake(policy, {"/", "", "Bearer s3cret"}).allowed());
  const AccessDecision none = CheckHandshake(policy, {"/", "", ""});
  EXPECT_EQ(none.http_status, 401);
  EXPECT_EQ(none.reason, "no token");
  EXPECT_EQ(CheckHandshake(policy, {"/?token=s3cres", "", ""}).reason, "wrong token");
  EXPECT_EQ(CheckHandshake(policy, {"/?token=s3cret0", "", ""}).http_status, 401);
  // No token asked: anyone (that the origin check lets through).
  EXPECT_TRUE(CheckHandshake(AccessPolicy{}, {"/", "", ""}).allowed());
}

TEST(Access, BrowsersFromOtherSitesAreRefusedUnlessListed) {
  for (const char* origin : {"http://localhost:8080", "https://localhost", "http://127.0.0.1:3000",
                             "http://127.1.2.3", "http://[::1]:8080"}) {
    EXPECT_TRUE(IsLoopbackOrigin(origin)) << origin;
  }
  for (const char* origin :
       {"https://evil.example", "http://localhost.evil.example", "http://127.0.0.1.evil.example",
        "http://10.0.0.1", "null", "file://", "http://127.0.0"}) {
    EXPECT_FALSE(IsLoopbackOrigin(origin)) << origin;
  }
  const AccessPolicy closed{};
  const AccessDecision refused = CheckHandshake(closed, {"/", "https://evil.example", ""});
  EXPECT_EQ(refused.http_status, 403);
  EXPECT_NE(refused.reason.find("https://evil.example"), std::string::npos);
  EXPECT_TRUE(CheckHandshake(closed, {"/", "http://localhost:8080", ""}).allowed());
  const AccessPolicy hosted{"", {"https://app.foxglove.dev"}};
  EXPECT_TRUE(CheckHandshake(hosted, {"/", "https://app.foxglove.dev", ""}).allowed());
  EXPECT_EQ(CheckHandshake(hosted, {"/", "https://app.foxglove.dev.evil", ""}).http_status, 403);
  EXPECT_TRUE(CheckHandshake(AccessPolicy{"", {"*"}}, {"/", "https://anywhere", ""}).allowed());
  // The origin is checked first: a listed token does not open the door to another site.
  EXPECT_EQ(CheckHandshake(AccessPolicy{"t", {}}, {"/?token=t", "https://evil.example", ""}).http_status,
            403);
}

TEST(Access, TokensAreLongRandomAndDifferent) {
  const std::string a = NewAccessToken();
  const std::string b = NewAccessToken();
  EXPECT_EQ(a.size(), 64u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, b);
}

using Client = websocketpp::client<websocketpp::config::asio_client>;

// The handshake's outcome: 101 when the connection opened, else the HTTP status.
int Handshake(std::uint16_t port, const std::string& resource, const std::string& origin) {
  Client client;
  client.clear_access_channels(websocketpp::log::alevel::all);
  client.clear_error_channels(websocketpp::log::elevel::all);
  client.init_asio();
  int result = -1;
  client.set_open_handler([&](websocketpp::connection_hdl hdl) {
    result = 101;
    client.close(hdl, websocketpp::close::status::normal, "");
  });
  client.set_fail_handler([&](websocketpp::connection_hdl hdl) {
    result = static_cast<int>(client.get_con_from_hdl(hdl)->get_response_code());
  });
  std::error_code ec;
  auto connection = client.get_connection("ws://127.0.0.1:" + std::to_string(port) + resource, ec);
  if (ec) return -2;
  connection->add_subprotocol(std::string(kSubprotocol));
  if (!origin.empty()) connection->replace_header("Origin", origin);
  client.connect(connection);
  client.run();
  return result;
}

TEST(AccessHandshake, ARealClientIsRefusedWithTheHttpStatusBeforeTheUpgrade) {
  ServerOptions options;
  options.address = "127.0.0.1";
  options.port = 0;
  options.access.token = NewAccessToken();
  auto server = Server::Start(options, nullptr);
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  const std::uint16_t port = (*server)->port();
  EXPECT_EQ(Handshake(port, "/", ""), 401);
  EXPECT_EQ(Handshake(port, "/?token=wrong", ""), 401);
  EXPECT_EQ(Handshake(port, "/?token=" + options.access.token, "https://evil.example"), 403);
  EXPECT_EQ(Handshake(port, "/?token=" + options.access.token, ""), 101);
  EXPECT_EQ(Handshake(port, "/?token=" + options.access.token, "http://localhost:8080"), 101);
  const ServerStats stats = (*server)->Stats();
  EXPECT_EQ(stats.rejected, 3u);
  EXPECT_EQ(stats.connections, 2u);
  (*server)->Stop();
}

// A viewer's default publish topics, advertised on a server that takes none, twice (a
// reconnecting panel): one warning per topic, never an error.
TEST(AccessHandshake, RefusedAdvertisementsAreOneWarningPerTopic) {
  ServerOptions options;
  options.address = "127.0.0.1";
  options.port = 0;
  auto server = Server::Start(options, nullptr);
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  Client client;
  client.clear_access_channels(websocketpp::log::alevel::all);
  client.clear_error_channels(websocketpp::log::elevel::all);
  client.init_asio();
  std::vector<std::string> statuses;
  const std::string advertise =
      R"({"op":"advertise","channels":[{"id":1,"topic":"/clicked_point","encoding":"json","schemaName":"x"},)"
      R"({"id":2,"topic":"/initialpose","encoding":"json","schemaName":"x"}]})";
  client.set_open_handler([&](websocketpp::connection_hdl hdl) {
    client.send(hdl, advertise, websocketpp::frame::opcode::text);
    client.send(hdl, advertise, websocketpp::frame::opcode::text);
    client.set_timer(
        500, [&, hdl](const std::error_code&) { client.close(hdl, websocketpp::close::status::normal, ""); });
  });
  client.set_message_handler([&](websocketpp::connection_hdl, Client::message_ptr message) {
    if (message->get_payload().find("\"op\":\"status\"") != std::string::npos) {
      statuses.push_back(message->get_payload());
    }
  });
  std::error_code ec;
  auto connection = client.get_connection("ws://127.0.0.1:" + std::to_string((*server)->port()) + "/", ec);
  ASSERT_FALSE(ec) << ec.message();
  connection->add_subprotocol(std::string(kSubprotocol));
  client.connect(connection);
  client.run();
  ASSERT_EQ(statuses.size(), 2u) << (statuses.empty() ? "" : statuses.front());
  for (const std::string& status : statuses) {
    EXPECT_NE(status.find("\"level\":1"), std::string::npos) << status;
    EXPECT_NE(status.find("client publish is disabled"), std::string::npos) << status;
  }
  EXPECT_EQ((*server)->Stats().refused, 4u);  // every refusal counted
  (*server)->Stop();
}

}  // namespace
}  // namespace rover::live
