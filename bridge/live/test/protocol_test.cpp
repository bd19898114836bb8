#include "rover/live/protocol.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <random>

namespace rover::live {
namespace {

template <class T>
const T& As(const ClientOp& op) {
  EXPECT_TRUE(std::holds_alternative<T>(op))
      << (std::holds_alternative<ParseError>(op) ? std::get<ParseError>(op).message
                                                 : std::string("other op"));
  return std::get<T>(op);
}

TEST(Protocol, ServerMessagesAreTheSpecsJson) {
  ServerInfo info{"rover-bridge", {"clientPublish"}, {"json", "cdr"}, "s1"};
  const auto j = nlohmann::json::parse(ServerInfoJson(info));
  EXPECT_EQ(j["op"], "serverInfo");
  EXPECT_EQ(j["capabilities"][0], "clientPublish");
  EXPECT_EQ(j["supportedEncodings"][1], "cdr");
  const auto adv = nlohmann::json::parse(
      AdvertiseJson({{7, "rt/rover/state", "cdr", "rover::msg::VehicleState", "module x {};", "omgidl"}}));
  EXPECT_EQ(adv["op"], "advertise");
  EXPECT_EQ(adv["channels"][0]["id"], 7);
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "omgidl");
  EXPECT_EQ(nlohmann::json::parse(UnadvertiseJson({3, 4}))["channelIds"][1], 4);
  const auto status = nlohmann::json::parse(StatusJson(StatusLevel::kError, "bad \xff input"));
  EXPECT_EQ(status["level"], 2);
}

TEST(Protocol, MessageDataFrameLayout) {
  const std::byte payload[3] = {std::byte{0xaa}, std::byte{0xbb}, std::byte{0xcc}};
  std::string frame;
  AppendMessageData(0x01020304u, 0x1122334455667788ull, payload, 3, &frame);
  ASSERT_EQ(frame.size(), 16u);
  EXPECT_EQ(static_cast<unsigned char>(frame[0]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(frame[1]), 0x04);  // little endian
  EXPECT_EQ(static_cast<unsigned char>(frame[5]), 0x88);
  EXPECT_EQ(static_cast<unsigned char>(frame[15]), 0xcc);
}

TEST(Protocol, ParsesClientOps) {
  const ClientOp op1 = ParseClientText(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3}]})");
  const auto& sub = As<SubscribeOp>(op1);
  ASSERT_EQ(sub.subscriptions.size(), 1u);
  EXPECT_EQ(sub.subscriptions[0].channel_id, 3u);
  const ClientOp op2 = ParseClientText(R"({"op":"unsubscribe","subscriptionIds":[0,1]})");
  EXPECT_EQ(As<UnsubscribeOp>(op2).subscription_ids.size(), 2u);
  const ClientOp op3 = ParseClientText(
      R"({"op":"advertise","channels":[{"id":1,"topic":"rt/cmd_vel","encoding":"json","schemaName":"geometry_msgs/msg/Twist"}]})");
  EXPECT_EQ(As<ClientAdvertiseOp>(op3).channels[0].topic, "rt/cmd_vel");
  const ClientOp op4 = ParseClientText(R"({"op":"unadvertise","channelIds":[1]})");
  EXPECT_EQ(As<ClientUnadvertiseOp>(op4).channel_ids[0], 1u);
  const ClientOp op5 = ParseClientText(R"({"op":"getParameters","parameterNames":[]})");
  EXPECT_EQ(As<UnsupportedOp>(op5).op, "getParameters");
  const std::byte msg[6] = {std::byte{1}, std::byte{2}, std::byte{0},
                            std::byte{0}, std::byte{0}, std::byte{'x'}};
  const ClientOp op6 = ParseClientBinary(msg, 6);
  const auto& m = As<ClientMessageOp>(op6);
  EXPECT_EQ(m.channel_id, 2u);
  EXPECT_EQ(m.payload.size(), 1u);
}

TEST(Protocol, RejectsMalformedInput) {
  for (const char* text :
       {"", "{", "[]", "42", R"({"op":7})", R"({"op":"frobnicate"})", R"({"op":"subscribe"})",
        R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
        R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
        R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4294967296}]})",
        R"({"op":"advertise","channels":[{"id":1}]})", R"({"op":"unsubscribe","subscriptionIds":"0"})"}) {
    EXPECT_TRUE(std::holds_alternative<ParseError>(ParseClientText(text))) << text;
  }
  const std::byte short_frame[3] = {std::byte{1}, std::byte{0}, std::byte{0}};
  EXPECT_TRUE(std::holds_alternative<ParseError>(ParseClientBinary(short_frame, 3)));
  EXPECT_TRUE(std::holds_alternative<ParseError>(ParseClientBinary(short_frame, 0)));
  const std::byte bad_opcode[5] = {std::byte{0x7f}};
  EXPECT_TRUE(std::holds_alternative<ParseError>(ParseClientBinary(bad_opcode, 5)));
}

TEST(Protocol, SeededGarbageNeverThrows) {
  std::mt19937 rng(1234);
  for (int i = 0; i < 2000; ++i) {
    std::string text(rng() % 64, '\0');
    for (auto& c : text) c = static_cast<char>(rng() % 256);
    EXPECT_NO_THROW((void)ParseClientText(text));
    EXPECT_NO_THROW((void)ParseClientBinary(reinterpret_cast<const std::byte*>(text.data()), text.size()));
  }
}

}  // namespace
}  // namespace rover::live
