#include "rover/live/client_publish.hpp"

#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cmath>
#include <limits>

namespace rover::live {
namespace {

Result<PublishSample> Json(std::string_view topic, std::string_view text) {
  ConvertContext context;
  context.now_ns = 42;
  return ConvertClientMessage(topic, "json", reinterpret_cast<const std::byte*>(text.data()), text.size(),
                              context);
}

template <class T>
std::vector<std::byte> Cdr(T value) {
  std::vector<char> buffer(4096);
  eprosima::fastcdr::FastBuffer fb(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  value.serialize(cdr);
  const auto* p = reinterpret_cast<const std::byte*>(buffer.data());
  return {p, p + cdr.getSerializedDataLength()};
}

TEST(ClientPublish, OnlyThreeTopicsArePublishable) {
  EXPECT_TRUE(IsPublishable("rt/cmd_vel"));
  EXPECT_TRUE(IsPublishable("rt/rover/cmd"));
  EXPECT_TRUE(IsPublishable("rt/rover/estop"));
  EXPECT_FALSE(IsPublishable("rt/rover/state"));
  const auto refused = Json("rt/rover/state", "{}");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kPermissionDenied);
  EXPECT_EQ(refused.status().message(), "topic rt/rover/state cannot be published by clients");
}

TEST(ClientPublish, TeleopTwistJson) {
  const auto s = Json("rt/cmd_vel", R"({"linear":{"x":0.5,"y":0,"z":0},"angular":{"x":0,"y":0,"z":0.2}})");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const auto& t = std::get<geometry_msgs::msg::dds_::Twist_>(*s);
  EXPECT_DOUBLE_EQ(t.linear().x(), 0.5);
  EXPECT_DOUBLE_EQ(t.angular().z(), 0.2);
}

TEST(ClientPublish, BadJsonIsRefusedWithAReason) {
  struct Case {
    const char* text;
    const char* message;
  };
  for (const Case& c :
       {Case{"not json", "invalid JSON"}, Case{"[1,2]", "the message must be a JSON object"},
        Case{"{}", "Twist: needs 'linear' and/or 'angular'"},
        Case{R"({"linear":{"x":"fast"}})", "Twist.linear.x must be a number"},
        Case{R"({"linear":{"x":1e999}})", "invalid JSON"}, Case{R"({"linear":{"x":NaN}})", "invalid JSON"},
        Case{R"({"linear":{"q":1}})", "Twist.linear: unknown field 'q'"},
        Case{R"({"speed":1})", "Twist: unknown field 'speed'"},
        Case{R"({"linear":[1,2,3]})", "Twist.linear must be an object {x, y, z}"}}) {
    const auto s = Json("rt/cmd_vel", c.text);
    ASSERT_FALSE(s.ok()) << c.text;
    EXPECT_EQ(s.status().message(), c.message) << c.text;
  }
}

TEST(ClientPublish, RoverCommandAndEstopJson) {
  auto s = Json(
      "rt/rover/cmd",
      R"({"vehicle_id":"rover1","seq":3,"enable":true,"twist":{"linear_mps":{"x":0.3},"angular_radps":{"z":0.1}}})");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const auto& cmd = std::get<rover::msg::BodyTwistCommand>(*s);
  EXPECT_EQ(cmd.vehicle_id(), "rover1");
  EXPECT_EQ(cmd.stamp_ns(), 42);  // filled with the bridge's clock
  EXPECT_EQ(cmd.operator_id(), "foxglove");
  EXPECT_DOUBLE_EQ(cmd.twist().linear_mps().x(), 0.3);
  const auto no_twist = Json("rt/rover/cmd", R"({"vehicle_id":"rover1","seq":3,"enable":true})");
  ASSERT_FALSE(no_twist.ok());
  EXPECT_EQ(no_twist.status().message(), "BodyTwistCommand: an enabled command needs 'twist'");
  const auto negative_seq = Json("rt/rover/cmd", R"({"vehicle_id":"rover1","seq":-3,"enable":false})");
  ASSERT_FALSE(negative_seq.ok());
  EXPECT_EQ(negative_seq.status().message(), "BodyTwistCommand.seq must be a non-negative integer");
  const auto no_vehicle = Json("rt/rover/cmd", R"({"seq":3,"enable":false})");
  ASSERT_FALSE(no_vehicle.ok());
  EXPECT_EQ(no_vehicle.status().message(), "BodyTwistCommand: missing field 'vehicle_id'");
  s = Json("rt/rover/estop", R"({"vehicle_id":"rover1","seq":1,"engaged":true,"reason":"test"})");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_TRUE(std::get<rover::msg::EmergencyStop>(*s).engaged());
  const auto not_bool = Json("rt/rover/estop", R"({"vehicle_id":"rover1","seq":1,"engaged":"yes"})");
  ASSERT_FALSE(not_bool.ok());
  EXPECT_EQ(not_bool.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(not_bool.status().message(), "EmergencyStop: 'engaged' must be given as true or false");
}

TEST(ClientPublish, CdrRoundTripAndGarbage) {
  geometry_msgs::msg::dds_::Twist_ twist;
  twist.linear().x(0.25);
  const auto bytes = Cdr(twist);
  ConvertContext context;
  auto s = ConvertClientMessage("rt/cmd_vel", "cdr", bytes.data(), bytes.size(), context);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_DOUBLE_EQ(std::get<geometry_msgs::msg::dds_::Twist_>(*s).linear().x(), 0.25);

  const auto truncated = ConvertClientMessage("rt/cmd_vel", "cdr", bytes.data(), 10, context);
  ASSERT_FALSE(truncated.ok());
  EXPECT_EQ(truncated.status().message().rfind("cdr message does not decode: ", 0), 0u)
      << truncated.status().message();
  const auto header_only = ConvertClientMessage("rt/cmd_vel", "cdr", bytes.data(), 3, context);
  ASSERT_FALSE(header_only.ok());
  EXPECT_EQ(header_only.status().message(), "cdr message shorter than its 4-byte encapsulation header");
  twist.angular().z(std::numeric_limits<double>::quiet_NaN());
  const auto nan_bytes = Cdr(twist);
  const auto nan = ConvertClientMessage("rt/cmd_vel", "cdr", nan_bytes.data(), nan_bytes.size(), context);
  ASSERT_FALSE(nan.ok());
  EXPECT_EQ(nan.status().message(), "Twist: non-finite value");
  const auto protobuf = ConvertClientMessage("rt/cmd_vel", "protobuf", bytes.data(), bytes.size(), context);
  ASSERT_FALSE(protobuf.ok());
  EXPECT_EQ(protobuf.status().code(), StatusCode::kUnsupported);
  EXPECT_EQ(protobuf.status().message(), "unsupported encoding 'protobuf' (json or cdr)");
}

}  // namespace
}  // namespace rover::live
