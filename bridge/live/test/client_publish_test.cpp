#include "rover/live/client_publish.hpp"

#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cmath>
#include <limits>

namespace rover::live {
namespace {

std::optional<PublishSample> Json(std::string_view topic, std::string_view text, std::string* error) {
  ConvertContext context;
  context.now_ns = 42;
  return ConvertClientMessage(topic, "json", reinterpret_cast<const std::byte*>(text.data()), text.size(),
                              context, error);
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
  std::string error;
  EXPECT_FALSE(Json("rt/rover/state", "{}", &error));
}

TEST(ClientPublish, TeleopTwistJson) {
  std::string error;
  const auto s =
      Json("rt/cmd_vel", R"({"linear":{"x":0.5,"y":0,"z":0},"angular":{"x":0,"y":0,"z":0.2}})", &error);
  ASSERT_TRUE(s) << error;
  const auto& t = std::get<geometry_msgs::msg::dds_::Twist_>(*s);
  EXPECT_DOUBLE_EQ(t.linear().x(), 0.5);
  EXPECT_DOUBLE_EQ(t.angular().z(), 0.2);
}

TEST(ClientPublish, BadJsonIsRefusedWithAReason) {
  for (const char* text :
       {"not json", "[1,2]", "{}", R"({"linear":{"x":"fast"}})", R"({"linear":{"x":1e999}})",
        R"({"linear":{"x":NaN}})", R"({"linear":{"q":1}})", R"({"speed":1})", R"({"linear":[1,2,3]})"}) {
    std::string error;
    EXPECT_FALSE(Json("rt/cmd_vel", text, &error)) << text;
    EXPECT_FALSE(error.empty()) << text;
  }
}

TEST(ClientPublish, RoverCommandAndEstopJson) {
  std::string error;
  auto s = Json(
      "rt/rover/cmd",
      R"({"vehicle_id":"rover1","seq":3,"enable":true,"twist":{"linear_mps":{"x":0.3},"angular_radps":{"z":0.1}}})",
      &error);
  ASSERT_TRUE(s) << error;
  const auto& cmd = std::get<rover::msg::BodyTwistCommand>(*s);
  EXPECT_EQ(cmd.vehicle_id(), "rover1");
  EXPECT_EQ(cmd.stamp_ns(), 42);  // filled with the bridge's clock
  EXPECT_EQ(cmd.operator_id(), "foxglove");
  EXPECT_DOUBLE_EQ(cmd.twist().linear_mps().x(), 0.3);
  EXPECT_FALSE(Json("rt/rover/cmd", R"({"vehicle_id":"rover1","seq":3,"enable":true})", &error));
  EXPECT_FALSE(Json("rt/rover/cmd", R"({"vehicle_id":"rover1","seq":-3,"enable":false})", &error));
  s = Json("rt/rover/estop", R"({"vehicle_id":"rover1","seq":1,"engaged":true,"reason":"test"})", &error);
  ASSERT_TRUE(s) << error;
  EXPECT_TRUE(std::get<rover::msg::EmergencyStop>(*s).engaged());
  EXPECT_FALSE(Json("rt/rover/estop", R"({"vehicle_id":"rover1","seq":1,"engaged":"yes"})", &error));
}

TEST(ClientPublish, CdrRoundTripAndGarbage) {
  geometry_msgs::msg::dds_::Twist_ twist;
  twist.linear().x(0.25);
  const auto bytes = Cdr(twist);
  ConvertContext context;
  std::string error;
  auto s = ConvertClientMessage("rt/cmd_vel", "cdr", bytes.data(), bytes.size(), context, &error);
  ASSERT_TRUE(s) << error;
  EXPECT_DOUBLE_EQ(std::get<geometry_msgs::msg::dds_::Twist_>(*s).linear().x(), 0.25);

  EXPECT_FALSE(ConvertClientMessage("rt/cmd_vel", "cdr", bytes.data(), 10, context, &error));  // truncated
  twist.angular().z(std::numeric_limits<double>::quiet_NaN());
  const auto nan_bytes = Cdr(twist);
  EXPECT_FALSE(
      ConvertClientMessage("rt/cmd_vel", "cdr", nan_bytes.data(), nan_bytes.size(), context, &error));
  EXPECT_NE(error.find("finite"), std::string::npos);
  EXPECT_FALSE(ConvertClientMessage("rt/cmd_vel", "protobuf", bytes.data(), bytes.size(), context, &error));
}

}  // namespace
}  // namespace rover::live
