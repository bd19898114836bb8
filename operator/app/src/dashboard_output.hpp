#pragma once
// rover-operator's dashboard output: renders on demand (periodic snapshot,
// video frame, published frame, SIGUSR1) on its own thread, so the command
// loop never waits for a render or a PNG encode (their cost: docs/BENCHMARKS.md
// "Operator app").
#include <opencv2/videoio.hpp>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "app_state.hpp"
#include "foxglove_msgsPubSubTypes.h"
#include "rover/dashboard/renderer.hpp"
#include "rover/dashboard/snapshot.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/operator/render_schedule.hpp"

namespace rover::op::app {

class DashboardOutput {
 public:
  DashboardOutput(const OperatorConfig& config, Shared& shared, const char* source_name,
                  rover::dds::Participant& participant);
  /// Finish() if the thread was started and Finish() not called yet, so an
  /// exception in the command loop still joins the thread and snaps.
  ~DashboardOutput();
  DashboardOutput(const DashboardOutput&) = delete;
  DashboardOutput& operator=(const DashboardOutput&) = delete;

  /// The output directory, the video file and the frame writer, or why one failed.
  [[nodiscard]] Status Open();
  void Start();
  /// Stops the thread, then renders the exit snapshot (and the last video frame).
  void Finish();

 private:
  void Loop();
  void RenderAndEmit(bool snapshot, bool video, bool frame, const std::string& tag);
  void CopyInput(int64_t now_mono, int64_t now_wall);

  const OperatorConfig& config_;
  Shared& shared_;
  const char* source_name_;
  rover::dds::Participant& participant_;
  rover::dashboard::SnapshotNamer namer_;
  RenderSchedule schedule_;
  rover::dashboard::DashboardRenderer renderer_;
  rover::dashboard::DashboardInput input_;
  rover::dashboard::History history_{1};
  cv::VideoWriter video_;
  std::unique_ptr<rover::dds::Writer<foxglove::CompressedImagePubSubType>> frame_writer_;
  foxglove::CompressedImage image_msg_;
  std::thread thread_;
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  bool started_ = false;
  bool finished_ = false;
  uint64_t snapshots_ = 0, video_frames_ = 0, published_frames_ = 0;
};

}  // namespace rover::op::app
