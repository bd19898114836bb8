#include "rover/dashboard/snapshot.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "rover/dashboard/renderer.hpp"
#include "test_states.hpp"

namespace rover::dashboard {
namespace {

TEST(Encode, PngRoundTripIsLossless) {
  History history;
  DashboardRenderer renderer;
  const cv::Mat frame = renderer.Render(testing::StepClimbInput(history)).clone();
  const std::vector<uint8_t> png = EncodePng(frame);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  const cv::Mat back = cv::imdecode(png, cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), cv::Size(1280, 720));
  EXPECT_EQ(cv::norm(frame, back, cv::NORM_INF), 0.0);
}

TEST(Encode, JpegDecodesToTheSameSize) {
  History history;
  DashboardRenderer renderer;
  const cv::Mat frame = renderer.Render(testing::StepClimbInput(history)).clone();
  const std::vector<uint8_t> jpg = EncodeJpeg(frame, 85);
  ASSERT_GT(jpg.size(), 2u);
  EXPECT_EQ(jpg[0], 0xFF);
  EXPECT_EQ(jpg[1], 0xD8);  // SOI marker
  const cv::Mat back = cv::imdecode(jpg, cv::IMREAD_COLOR);
  EXPECT_EQ(back.size(), cv::Size(1280, 720));
  // Lossy, but close: mean absolute error of a few gray levels at quality 85.
  EXPECT_LT(cv::norm(frame, back, cv::NORM_L1) / static_cast<double>(frame.total() * 3), 6.0);
  EXPECT_LT(EncodeJpeg(frame, 10).size(), jpg.size());
}

TEST(Encode, BadImagesGiveEmptyBytesNotThrows) {
  EXPECT_TRUE(EncodePng(cv::Mat()).empty());
  EXPECT_TRUE(EncodeJpeg(cv::Mat()).empty());
  cv::Mat weird(4, 4, CV_64FC2);
  weird.setTo(cv::Scalar(0.5, 0.5));
  EXPECT_NO_THROW((void)EncodePng(weird));
  EXPECT_NO_THROW((void)EncodeJpeg(weird, 500));
}

TEST(SnapshotNamer, TimestampedNamesInTheFolder) {
  EXPECT_EQ(FormatUtcBasic(1'797'178'500'123'000'000), "20261213T161500.123Z");
  EXPECT_EQ(FormatUtcBasic(0), "19700101T000000.000Z");
  EXPECT_EQ(FormatUtcBasic(-1'000'000), "19691231T235959.999Z");
  SnapshotNamer namer("/tmp/out/", "dashboard");
  EXPECT_EQ(namer.folder(), "/tmp/out");
  EXPECT_EQ(namer.Next(1'797'178'500'123'456'789), "/tmp/out/dashboard-20261213T161500.123Z.png");
  // Same millisecond again: a suffix, never an overwrite.
  EXPECT_EQ(namer.Next(1'797'178'500'123'999'999), "/tmp/out/dashboard-20261213T161500.123Z-1.png");
  EXPECT_EQ(namer.Next(1'797'178'500'123'000'000), "/tmp/out/dashboard-20261213T161500.123Z-2.png");
  EXPECT_EQ(namer.Next(1'797'178'500'124'000'000, "jpg", "exit"),
            "/tmp/out/dashboard-20261213T161500.124Z-exit.jpg");
  SnapshotNamer here("");
  EXPECT_EQ(here.Next(0), "dashboard-19700101T000000.000Z.png");
}

}  // namespace
}  // namespace rover::dashboard
