#include "dashboard_output.hpp"

#include <algorithm>
#include <filesystem>

#include "rover/common/file.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/qos.hpp"
#include "rover/idl/topics.hpp"
#include "rover/operator/convert.hpp"

namespace rover::op::app {
namespace {

namespace db = rover::dashboard;

}  // namespace

DashboardOutput::DashboardOutput(const OperatorConfig& config, Shared& shared, const char* source_name,
                                 rover::dds::Participant& participant)
    : config_(config),
      shared_(shared),
      source_name_(source_name),
      participant_(participant),
      namer_(config.dashboard.output_dir, "dashboard"),
      schedule_(rover::SystemClock::Instance().MonotonicNs(), config.dashboard.snapshot_period_s,
                config.dashboard.video_file.empty() ? 0.0 : config.dashboard.video_fps,
                config.dashboard.publish_frames_hz) {}

DashboardOutput::~DashboardOutput() {
  if (started_ && !finished_) Finish();
}

Status DashboardOutput::Open() {
  std::error_code ec;
  std::filesystem::create_directories(config_.dashboard.output_dir, ec);
  if (ec) {
    return Status(StatusCode::kIoError,
                  "cannot create output dir '" + config_.dashboard.output_dir + "': " + ec.message());
  }
  if (!config_.dashboard.video_file.empty()) {
    video_.open(config_.dashboard.video_file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                config_.dashboard.video_fps, cv::Size(1280, 720));
    if (!video_.isOpened()) {
      return Status(StatusCode::kIoError, "cannot open video file '" + config_.dashboard.video_file +
                                              "' (OpenCV VideoWriter, MJPG; use an .avi name)");
    }
  }
  if (config_.dashboard.publish_frames_hz > 0.0) {
    // With a bulk cap the frames go out through the participant's flow controller (Run
    // made it), in small packets behind which a command waits at most a few ms.
    using FrameWriter = rover::dds::Writer<foxglove::CompressedImagePubSubType>;
    if (config_.link.bulk_limit_kbit_s > 0.0) {
      ROVER_ASSIGN_OR_RETURN(frame_writer_,
                             FrameWriter::Create(participant_, topics::kDashboardImage,
                                                 rover::dds::BulkWriterQos(topics::kDashboardImage.qos)));
    } else {
      ROVER_ASSIGN_OR_RETURN(frame_writer_, FrameWriter::Create(participant_, topics::kDashboardImage));
    }
  }
  return Status::Ok();
}

void DashboardOutput::Start() {
  thread_ = std::thread([this] { Loop(); });
  started_ = true;
}

void DashboardOutput::Finish() {
  finished_ = true;
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  RenderAndEmit(true, !config_.dashboard.video_file.empty(), false, "exit");
  if (video_.isOpened()) video_.release();
  ROVER_LOG_INFO("dashboard: {} snapshot(s) in {}, {} video frame(s), {} published frame(s)", snapshots_,
                 config_.dashboard.output_dir, video_frames_, published_frames_);
}

void DashboardOutput::Loop() {
  const auto& clock = rover::SystemClock::Instance();
  std::unique_lock<std::mutex> lock(wake_mutex_);
  while (!stop_) {
    const int64_t now = clock.MonotonicNs();
    // Wake at the next deadline, and at least every 50 ms to see SIGUSR1.
    const int64_t wait_ns = std::clamp<int64_t>(schedule_.NextDueNs() - now, 0, 50'000'000);
    wake_.wait_for(lock, std::chrono::nanoseconds(wait_ns), [this] { return stop_; });
    if (stop_) break;
    const auto due = schedule_.Poll(clock.MonotonicNs());
    const bool usr1 = g_snapshot_request.exchange(false);
    if (!due.any() && !usr1) continue;
    lock.unlock();
    RenderAndEmit(due.snapshot || usr1, due.video, due.frame, usr1 ? "sigusr1" : "");
    lock.lock();
  }
}

void DashboardOutput::CopyInput(int64_t now_mono, int64_t now_wall) {
  {
    std::lock_guard<std::mutex> lock(shared_.mutex);
    input_.state = shared_.state;
    input_.description = shared_.description;
    input_.diagnostics = shared_.diagnostics;
    input_.prediction = shared_.prediction;
    if (input_.prediction.has_prediction) {
      input_.prediction.age_s = rover::NsToS(now_mono - shared_.prediction_received_mono_ns);
    }
    history_ = shared_.history;
    input_.link =
        ToLinkHealth(shared_.link.Snapshot(now_mono, now_wall), shared_.command_rate.RateHz(now_mono),
                     shared_.commands_sent, source_name_, shared_.input_detail);
  }
  input_.history = &history_;
  input_.wall_ns = now_wall;
}

void DashboardOutput::RenderAndEmit(bool snapshot, bool video, bool frame, const std::string& tag) {
  const auto& clock = rover::SystemClock::Instance();
  const int64_t now_wall = clock.WallNs();
  CopyInput(clock.MonotonicNs(), now_wall);
  const cv::Mat& image = renderer_.Render(input_);
  if (snapshot) {
    const auto png = db::EncodePng(image, config_.dashboard.png_compression);
    const std::string path = namer_.Next(now_wall, "png", tag);
    const Status written =
        png.empty() ? Status(StatusCode::kInternal, "PNG encode failed") : WriteFileAtomically(path, png);
    if (!written.ok()) {
      ROVER_LOG_ERROR("snapshot: {}", written.message());
    } else {
      ++snapshots_;
      if (!tag.empty()) ROVER_LOG_INFO("snapshot ({}): {}", tag, path);
    }
  }
  if (video && video_.isOpened()) {
    video_.write(image);
    ++video_frames_;
  }
  if (frame && frame_writer_) {
    const auto jpeg = db::EncodeJpeg(image, config_.dashboard.jpeg_quality);
    if (!jpeg.empty()) {
      ToIdl(jpeg, "jpeg", now_wall, "dashboard/" + config_.vehicle_id, &image_msg_);
      frame_writer_->Write(image_msg_);
      ++published_frames_;
    }
  }
}

}  // namespace rover::op::app
