#include "rover/input/joystick.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <linux/joystick.h>

#include <cstring>
#include <deque>

namespace rover::input {
namespace {

std::vector<uint8_t> Record(uint32_t time_ms, int16_t value, uint8_t type, uint8_t number) {
  js_event e{time_ms, value, type, number};
  std::vector<uint8_t> bytes(sizeof e);
  std::memcpy(bytes.data(), &e, sizeof e);
  return bytes;
}

/// Hands out queued chunks, one per Read(); -1 once told to fail.
class FakeStream final : public ByteStream {
 public:
  void Push(std::vector<uint8_t> chunk) { chunks_.push_back(std::move(chunk)); }
  void Fail() { fail_ = true; }
  long Read(uint8_t* data, std::size_t size) override {
    if (fail_) return -1;
    if (chunks_.empty()) return 0;
    auto& chunk = chunks_.front();
    const std::size_t n = std::min(size, chunk.size());
    std::memcpy(data, chunk.data(), n);
    chunk.erase(chunk.begin(), chunk.begin() + static_cast<long>(n));
    if (chunk.empty()) chunks_.pop_front();
    return static_cast<long>(n);
  }

 private:
  std::deque<std::vector<uint8_t>> chunks_;
  bool fail_ = false;
};

TEST(JoystickEventDecoder, DecodesRecordsSplitAcrossReads) {
  auto bytes = Record(1000, -32767, JS_EVENT_AXIS, 1);
  const auto second = Record(1010, 1, JS_EVENT_BUTTON | JS_EVENT_INIT, 4);
  bytes.insert(bytes.end(), second.begin(), second.end());
  JoystickEventDecoder decoder;
  auto events = decoder.Feed(bytes.data(), 5);
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(decoder.pending_bytes(), 5u);
  events = decoder.Feed(bytes.data() + 5, 10);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].time_ms, 1000u);
  EXPECT_EQ(events[0].value, -32767);
  EXPECT_EQ(events[0].type, JoystickEvent::Type::kAxis);
  EXPECT_EQ(events[0].number, 1);
  EXPECT_FALSE(events[0].init);
  events = decoder.Feed(bytes.data() + 15, 1);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, JoystickEvent::Type::kButton);
  EXPECT_TRUE(events[0].init);
  EXPECT_EQ(events[0].number, 4);
  EXPECT_EQ(decoder.pending_bytes(), 0u);
  EXPECT_TRUE(decoder.Feed(nullptr, 8).empty());
}

TEST(JoystickEventDecoder, UnknownTypeIsReportedNotMisread) {
  const auto bytes = Record(1, 7, 0x04, 2);
  JoystickEventDecoder decoder;
  const auto events = decoder.Feed(bytes.data(), bytes.size());
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, JoystickEvent::Type::kUnknown);
}

TEST(JoystickTeleop, DeadmanMustBeHeldToDrive) {
  JoystickTeleop teleop;  // vx axis 1 scale -0.5, wz axis 0 scale -1.0, deadman 4
  FakeStream stream;
  stream.Push(Record(0, -32767, JS_EVENT_AXIS, 1));  // stick fully forward
  stream.Push(Record(0, 16384, JS_EVENT_AXIS, 0));   // half right
  ASSERT_TRUE(teleop.Poll(stream));
  EXPECT_FALSE(teleop.CurrentCommand().enable);
  EXPECT_TRUE(teleop.CurrentCommand().twist.isExactlyZero());

  stream.Push(Record(5, 1, JS_EVENT_BUTTON, 4));
  ASSERT_TRUE(teleop.Poll(stream));
  Command cmd = teleop.CurrentCommand();
  EXPECT_TRUE(cmd.enable);
  EXPECT_DOUBLE_EQ(cmd.twist[model::kVx], 0.5);
  // 16384/32767 = 0.50002, deadzone 0.1 rescaled: (0.50002 - 0.1) / 0.9.
  EXPECT_NEAR(cmd.twist[model::kWz], -(16384.0 / 32767.0 - 0.1) / 0.9, 1e-12);

  stream.Push(Record(9, 0, JS_EVENT_BUTTON, 4));  // released
  ASSERT_TRUE(teleop.Poll(stream));
  cmd = teleop.CurrentCommand();
  EXPECT_FALSE(cmd.enable);
  EXPECT_TRUE(cmd.twist.isExactlyZero());
}

TEST(JoystickTeleop, DeadmanHeldAtOpenDoesNotCount) {
  JoystickTeleop teleop;
  teleop.OnEvent({0, 1, JoystickEvent::Type::kButton, 4, /*init=*/true});
  teleop.OnEvent({0, -32767, JoystickEvent::Type::kAxis, 1, true});
  EXPECT_FALSE(teleop.deadman_held());
  EXPECT_FALSE(teleop.CurrentCommand().enable);
  teleop.OnEvent({1, 1, JoystickEvent::Type::kButton, 4, false});
  EXPECT_TRUE(teleop.CurrentCommand().enable);
  EXPECT_DOUBLE_EQ(teleop.CurrentCommand().twist[model::kVx], 0.5);  // the INIT axis state counts
}

TEST(JoystickTeleop, DeadzoneZeroesSmallDeflectionsContinuously) {
  JoystickTeleop teleop;
  teleop.OnEvent({0, 3000, JoystickEvent::Type::kAxis, 1, false});  // 0.092 < 0.1
  EXPECT_DOUBLE_EQ(teleop.AxisValue(1), 0.0);
  teleop.OnEvent({0, 3600, JoystickEvent::Type::kAxis, 1, false});  // just above
  EXPECT_GT(teleop.AxisValue(1), 0.0);
  EXPECT_LT(teleop.AxisValue(1), 0.02);  // (0.10987 - 0.1) / 0.9 = 0.011: no jump at the edge
  teleop.OnEvent({0, -32768, JoystickEvent::Type::kAxis, 1, false});  // clamps to -1
  EXPECT_DOUBLE_EQ(teleop.AxisValue(1), -1.0);
  EXPECT_DOUBLE_EQ(teleop.AxisValue(-1), 0.0);
  EXPECT_DOUBLE_EQ(teleop.AxisValue(999), 0.0);
}

TEST(JoystickTeleop, EstopButtonsActOnRealPressesOnly) {
  JoystickTeleop teleop;  // estop 1, clear 7
  teleop.OnEvent({0, 1, JoystickEvent::Type::kButton, 1, /*init=*/true});
  EXPECT_EQ(teleop.TakeEstopAction(), EstopAction::kNone);
  teleop.OnEvent({1, 1, JoystickEvent::Type::kButton, 1, false});
  teleop.OnEvent({2, 0, JoystickEvent::Type::kButton, 1, false});
  EXPECT_EQ(teleop.TakeEstopAction(), EstopAction::kEngage);
  EXPECT_EQ(teleop.TakeEstopAction(), EstopAction::kNone);
  teleop.OnEvent({3, 1, JoystickEvent::Type::kButton, 7, false});
  EXPECT_EQ(teleop.TakeEstopAction(), EstopAction::kClear);
  // Engage and clear in the same poll: the engage is not lost.
  teleop.OnEvent({4, 1, JoystickEvent::Type::kButton, 1, false});
  teleop.OnEvent({5, 1, JoystickEvent::Type::kButton, 7, false});
  EXPECT_EQ(teleop.TakeEstopAction(), EstopAction::kEngage);
}

TEST(JoystickTeleop, StreamFailureDisablesUntilReset) {
  JoystickTeleop teleop;
  FakeStream stream;
  stream.Push(Record(0, 1, JS_EVENT_BUTTON, 4));
  stream.Push(Record(0, -32767, JS_EVENT_AXIS, 1));
  ASSERT_TRUE(teleop.Poll(stream));
  EXPECT_TRUE(teleop.CurrentCommand().enable);
  stream.Fail();
  EXPECT_FALSE(teleop.Poll(stream));
  EXPECT_TRUE(teleop.stream_failed());
  EXPECT_FALSE(teleop.CurrentCommand().enable);
  teleop.Reset();
  EXPECT_FALSE(teleop.stream_failed());
  EXPECT_FALSE(teleop.CurrentCommand().enable);
  EXPECT_DOUBLE_EQ(teleop.AxisValue(1), 0.0);
}

TEST(JoystickDevice, AMissingDeviceIsNotFoundNamingIt) {
  const auto device = JoystickDevice::Open("/nonexistent/js0");
  ASSERT_FALSE(device.ok());
  EXPECT_EQ(device.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(device.status().message(), "/nonexistent/js0: No such file or directory");
}

TEST(JoystickDevice, AnOpenDeviceReadsWhatIsPending) {
  // A FIFO stands in for /dev/input/js*: non-blocking reads, nothing pending yet.
  const std::string path = ::testing::TempDir() + "/joystick_fifo_" + std::to_string(::getpid());
  ::unlink(path.c_str());
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  auto device = JoystickDevice::Open(path);
  ASSERT_TRUE(device.ok()) << device.status().message();
  uint8_t buf[8];
  EXPECT_LE((*device)->Read(buf, sizeof buf), 0);  // no writer: nothing to read, no block
  ::unlink(path.c_str());
}

}  // namespace
}  // namespace rover::input
