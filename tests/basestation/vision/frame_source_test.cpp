// Frame sources: the simulated camera, image folders, video files and V4L2 cameras (failure paths:
// no camera is attached to the machines the tests run on), timestamps and dropped-frame counting.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "ebug/vision/capture_sources.h"
#include "ebug/vision/marker_detector.h"
#include "ebug/vision/simulated_camera.h"
#include "sim_fixtures.h"

namespace vision = ebug::basestation::vision;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("ebug_frames_" + std::to_string(::getpid()) + "_" +
                                               testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

vision::SimScene one_marker(int id) {
  vision::SimScene scene;
  vision::SimMarker m;
  m.id = id;
  m.side_mm = 120;
  scene.markers.push_back(m);
  return scene;
}

}  // namespace

TEST(DropCounter, GapsInTheTimestampsCountAsDroppedFrames) {
  vision::DropCounter counter(30.0);
  for (std::int64_t t : {0, 33333, 66667, 100000}) counter.on_frame(t);
  EXPECT_EQ(counter.stats().dropped, 0u);
  counter.on_frame(200000);  // three periods later: two frames missing
  counter.on_frame(233333);
  counter.on_frame(245000);  // early (jitter) is not a drop
  EXPECT_EQ(counter.stats().delivered, 7u);
  EXPECT_EQ(counter.stats().dropped, 2u);
  EXPECT_THROW(vision::DropCounter(0.0), std::invalid_argument);
}

TEST(SimulatedCamera, RendersTheCurrentSceneWithStampsAndDrops) {
  vision::SimulatedCamera camera(vision::testing::overhead_camera(), {}, 25.0);
  camera.set_scene(one_marker(321));
  vision::Frame frame;
  ASSERT_TRUE(camera.read(frame));
  EXPECT_EQ(frame.image.size(), cv::Size(1280, 720));
  EXPECT_EQ(frame.sequence, 0u);
  EXPECT_EQ(frame.timestamp_us, 0);
  auto found = vision::MarkerDetector().detect(frame.image);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 321);

  camera.set_scene(one_marker(322));  // the world moved on
  camera.drop_frames(2);
  ASSERT_TRUE(camera.read(frame));
  EXPECT_EQ(frame.sequence, 1u);
  EXPECT_EQ(frame.timestamp_us, 120000);  // frame 3 at 25 fps
  EXPECT_EQ(camera.stats().delivered, 2u);
  EXPECT_EQ(camera.stats().dropped, 2u);
  found = vision::MarkerDetector().detect(frame.image);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 322);
  EXPECT_NE(camera.describe().find("1280x720"), std::string::npos);
}

TEST(SimulatedCamera, NoiseDiffersFromFrameToFrameButIsSeeded) {
  vision::RenderOptions noisy;
  noisy.noise_sigma = 5;
  vision::SimulatedCamera a(vision::testing::overhead_camera(), noisy);
  vision::SimulatedCamera b(vision::testing::overhead_camera(), noisy);
  vision::Frame a0, a1, b0;
  a.read(a0);
  a.read(a1);
  b.read(b0);
  EXPECT_EQ(cv::norm(a0.image, b0.image, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a0.image, a1.image, cv::NORM_INF), 0.0);
}

TEST(ImageFolderSource, ReadsImagesInNameOrderAndNamesAnUnreadableOne) {
  TempDir dir;
  cv::imwrite((dir.path / "b.png").string(), cv::Mat1b(10, 20, 100));
  cv::imwrite((dir.path / "a.png").string(), cv::Mat1b(10, 10, 50));
  std::ofstream(dir.path / "notes.txt") << "not an image";
  std::ofstream(dir.path / "c.png") << "truncated";
  vision::ImageFolderSource source(dir.path, 10.0);
  ASSERT_EQ(source.files().size(), 3u);
  vision::Frame frame;
  ASSERT_TRUE(source.read(frame));
  EXPECT_EQ(frame.image.cols, 10);
  ASSERT_TRUE(source.read(frame));
  EXPECT_EQ(frame.image.cols, 20);
  EXPECT_EQ(frame.timestamp_us, 100000);
  EXPECT_EQ(frame.sequence, 1u);
  EXPECT_NE(error_of([&] { source.read(frame); }).find("c.png"), std::string::npos);
  EXPECT_FALSE(source.read(frame));
}

TEST(ImageFolderSource, MissingOrEmptyFoldersAreErrors) {
  TempDir dir;
  EXPECT_NE(error_of([&] { vision::ImageFolderSource s(dir.path); }).find("contains no images"),
            std::string::npos);
  EXPECT_NE(error_of([&] { vision::ImageFolderSource s(dir.path / "nope"); }).find("not a directory"),
            std::string::npos);
}

TEST(VideoFileSource, PlaysARecordedFileAndReportsMissingOnes) {
  TempDir dir;
  const fs::path video = dir.path / "arena.avi";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, {1280, 720},
                           false);
    ASSERT_TRUE(writer.isOpened()) << "this OpenCV cannot write MJPG AVI files";
    vision::SimulatedCamera camera(vision::testing::overhead_camera());
    camera.set_scene(one_marker(55));
    vision::Frame frame;
    for (int i = 0; i < 3; ++i) {
      camera.read(frame);
      writer.write(frame.image);
    }
  }
  vision::VideoFileSource source(video);
  vision::Frame frame;
  int frames = 0;
  while (source.read(frame)) {
    EXPECT_EQ(frame.timestamp_us, frames * 100000);
    const auto found = vision::MarkerDetector().detect(frame.image);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].id, 55);
    ++frames;
  }
  EXPECT_EQ(frames, 3);
  EXPECT_NE(error_of([&] { vision::VideoFileSource s(dir.path / "none.avi"); }).find("no such file"),
            std::string::npos);
  std::ofstream(dir.path / "junk.avi") << "junk";
  EXPECT_NE(error_of([&] { vision::VideoFileSource s(dir.path / "junk.avi"); }).find("cannot be decoded"),
            std::string::npos);
}

TEST(CameraSource, MissingDeviceIsAClearError) {
  vision::CameraSettings settings;
  settings.device = "/dev/ebug-no-such-camera";
  const std::string error = error_of([&] { vision::CameraSource s(settings); });
  EXPECT_NE(error.find("/dev/ebug-no-such-camera"), std::string::npos);
  EXPECT_NE(error.find("no such device"), std::string::npos);
}

TEST(CameraSource, SomethingThatIsNotACameraIsAClearError) {
  TempDir dir;
  vision::CameraSettings settings;
  settings.device = (dir.path / "video0").string();
  std::ofstream(settings.device) << "not a device";
  const std::string error = error_of([&] { vision::CameraSource s(settings); });
  EXPECT_NE(error.find("cannot be opened"), std::string::npos) << error;
}
