#include "rover/input/keyboard_teleop.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rover::input {
namespace {

TEST(KeyboardTeleop, DirectionKeysFollowTeleopTwistKeyboard) {
  KeyboardTeleop teleop;
  struct Case {
    char key;
    double vx, wz;
  };
  // (linear 0.5 m/s, angular 1.0 rad/s defaults)
  for (const Case c :
       {Case{'i', 0.5, 0.0}, Case{',', -0.5, 0.0}, Case{'j', 0.0, 1.0}, Case{'l', 0.0, -1.0},
        Case{'u', 0.5, 1.0}, Case{'o', 0.5, -1.0}, Case{'m', -0.5, -1.0}, Case{'.', -0.5, 1.0}}) {
    EXPECT_EQ(teleop.OnKey(c.key, 10.0), KeyEffect::kMotion) << c.key;
    const Command cmd = teleop.CommandAt(10.0);
    EXPECT_TRUE(cmd.enable) << c.key;
    EXPECT_DOUBLE_EQ(cmd.twist[model::kVx], c.vx) << c.key;
    EXPECT_DOUBLE_EQ(cmd.twist[model::kWz], c.wz) << c.key;
    EXPECT_DOUBLE_EQ(cmd.twist[model::kVz], 0.0);
  }
  teleop.OnKey('t', 11.0);
  EXPECT_DOUBLE_EQ(teleop.CommandAt(11.0).twist[model::kVz], 0.1);  // 0.2 * 0.5 m/s
  teleop.OnKey('b', 11.0);
  EXPECT_DOUBLE_EQ(teleop.CommandAt(11.0).twist[model::kVz], -0.1);
}

TEST(KeyboardTeleop, HeldKeyStopsKeyTimeoutAfterTheLastRepeat) {
  KeyboardTeleop teleop;  // key_timeout 0.3 s, first press grace 0.6 s
  teleop.OnKey('i', 0.0);
  EXPECT_TRUE(teleop.CommandAt(0.55).enable);  // inside the terminal's repeat delay
  // Auto-repeat at 30 Hz from 0.5 s to 2.0 s.
  for (double t = 0.5; t <= 2.0 + 1e-9; t += 1.0 / 30.0) teleop.OnKey('i', t);
  const double last = 0.5 + 45.0 / 30.0;  // the last repeat fed above
  EXPECT_TRUE(teleop.CommandAt(last + 0.29).enable);
  EXPECT_DOUBLE_EQ(teleop.CommandAt(last + 0.29).twist[model::kVx], 0.5);
  const Command stopped = teleop.CommandAt(last + 0.31);
  EXPECT_FALSE(stopped.enable);
  EXPECT_TRUE(stopped.twist.isExactlyZero());
}

TEST(KeyboardTeleop, SingleTapMovesForTheFirstPressGraceOnly) {
  KeyboardTeleop teleop;
  teleop.OnKey('j', 5.0);
  EXPECT_TRUE(teleop.CommandAt(5.59).enable);
  EXPECT_FALSE(teleop.CommandAt(5.61).enable);

  KeyboardTeleopOptions options;
  options.first_press_hold_s = 0.0;  // pure key-repeat timeout
  KeyboardTeleop strict(options);
  strict.OnKey('j', 5.0);
  EXPECT_TRUE(strict.CommandAt(5.29).enable);
  EXPECT_FALSE(strict.CommandAt(5.31).enable);
}

TEST(KeyboardTeleop, StopKeysAndUnknownKeysStopImmediately) {
  for (char stop : {'k', ' ', 'a', '\x1b'}) {
    KeyboardTeleop teleop;
    teleop.OnKey('i', 1.0);
    teleop.OnKey(stop, 1.1);
    EXPECT_FALSE(teleop.CommandAt(1.1).enable) << static_cast<int>(stop);
  }
}

TEST(KeyboardTeleop, SpeedStepsScaleAndClamp) {
  KeyboardTeleop teleop;
  EXPECT_EQ(teleop.OnKey('q', 0.0), KeyEffect::kSpeedChange);
  EXPECT_NEAR(teleop.linear_speed_mps(), 0.55, 1e-12);
  EXPECT_NEAR(teleop.angular_speed_radps(), 1.1, 1e-12);
  teleop.OnKey('x', 0.0);  // linear only
  EXPECT_NEAR(teleop.linear_speed_mps(), 0.495, 1e-12);
  EXPECT_NEAR(teleop.angular_speed_radps(), 1.1, 1e-12);
  teleop.OnKey('c', 0.0);  // angular only
  EXPECT_NEAR(teleop.angular_speed_radps(), 0.99, 1e-12);
  teleop.OnKey('w', 0.0);
  teleop.OnKey('e', 0.0);
  teleop.OnKey('z', 0.0);
  EXPECT_NEAR(teleop.linear_speed_mps(), 0.495 * 1.1 * 0.9, 1e-12);
  // The new speed applies to the next motion key.
  teleop.OnKey('i', 1.0);
  EXPECT_NEAR(teleop.CommandAt(1.0).twist[model::kVx], 0.495 * 1.1 * 0.9, 1e-12);
  for (int i = 0; i < 200; ++i) teleop.OnKey('q', 2.0);
  EXPECT_DOUBLE_EQ(teleop.linear_speed_mps(), 2.0);
  EXPECT_DOUBLE_EQ(teleop.angular_speed_radps(), 3.0);
  for (int i = 0; i < 500; ++i) teleop.OnKey('z', 2.0);
  EXPECT_DOUBLE_EQ(teleop.linear_speed_mps(), 0.01);
}

TEST(KeyboardTeleop, EstopKeysRaiseOneShotActionsAndStop) {
  KeyboardTeleop teleop;
  teleop.OnKey('i', 0.0);
  EXPECT_EQ(teleop.OnKey('p', 0.1), KeyEffect::kEstop);
  EXPECT_FALSE(teleop.CommandAt(0.1).enable);
  EXPECT_EQ(teleop.TakeEstopAction(), EstopAction::kEngage);
  EXPECT_EQ(teleop.TakeEstopAction(), EstopAction::kNone);
  EXPECT_EQ(teleop.OnKey('r', 0.2), KeyEffect::kClearEstop);
  EXPECT_EQ(teleop.TakeEstopAction(), EstopAction::kClear);
  EXPECT_FALSE(teleop.quit_requested());
  EXPECT_EQ(teleop.OnKey('\x03', 0.3), KeyEffect::kQuit);
  EXPECT_TRUE(teleop.quit_requested());
}

TEST(KeyboardTeleop, NonFiniteTimesNeverMove) {
  KeyboardTeleop teleop;
  EXPECT_EQ(teleop.OnKey('i', std::nan("")), KeyEffect::kIgnored);
  EXPECT_FALSE(teleop.CommandAt(0.0).enable);
  teleop.OnKey('i', 0.0);
  EXPECT_FALSE(teleop.CommandAt(std::nan("")).enable);
}

}  // namespace
}  // namespace rover::input
