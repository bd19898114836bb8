#pragma once
// STAND-IN HARDWARE, NOT A DRIVER FOR ANY DEVICE: what the reference driver runs on in
// roverlink's own tests and when no hardware is attached. Replace it with a class that
// reads your IMUs and encoders and drives your motor controllers (HardwareInterface).
//
// It pretends: the rover stands level and still (every IMU measures +g up, no rotation),
// each wheel turns at exactly the last commanded rate (its angle integrates that rate),
// and no joint encoders are fitted (their valid flags stay false, as on a rover without
// them: they are optional).
#include <cstdint>
#include <mutex>

#include "hardware_interface.hpp"

namespace rover::driver {

class StandInHardware final : public HardwareInterface {
 public:
  [[nodiscard]] Status Open() override;
  void Read(hw::SensorFrame* frame) override;
  void WriteWheelRates(const WheelRates& rates_radps) override;

 private:
  std::mutex mutex_;  // Read and WriteWheelRates may come from different threads in a copy
  WheelRates commanded_radps_{};
  WheelRates angle_rad_{};
  int64_t last_read_ns_ = 0;  // monotonic; 0 before the first Read
  double elapsed_s_ = 0.0;    // since the first Read (the IMU integrals' time)
};

}  // namespace rover::driver
