// Camera model: calibration files in and out (with errors naming the field), look_at, projection and
// back-projection onto a plane.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "ebug/vision/camera_model.h"

namespace vision = ebug::basestation::vision;

namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("ebug_vision_" + std::to_string(::getpid()) + "_" + name);
}

constexpr const char* kCameraMatrixYaml = R"(camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 500., 0., 320., 0., 505., 240., 0., 0., 1. ]
)";

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string load_error(const std::filesystem::path& path) {
  try {
    vision::load_intrinsics(path.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CameraModel, CalibrationFileRoundTrips) {
  vision::CameraIntrinsics in = vision::CameraIntrinsics::from_horizontal_fov({1280, 720}, 1.1);
  in.distortion = (cv::Mat_<double>(1, 5) << -0.21, 0.05, 0.001, -0.002, 0.01);
  const auto path = temp_file("camera.yml");
  vision::save_intrinsics(path.string(), in, 0.31);
  const vision::CameraIntrinsics out = vision::load_intrinsics(path.string());
  EXPECT_EQ(out.image_size, cv::Size(1280, 720));
  EXPECT_LT(cv::norm(cv::Mat(out.camera_matrix), cv::Mat(in.camera_matrix)), 1e-9);
  EXPECT_LT(cv::norm(out.distortion, in.distortion), 1e-12);
  std::filesystem::remove(path);
}

TEST(CameraModel, ReadsOpenCvSampleStyleFiles) {
  const auto path = temp_file("sample.yml");
  write_text(path, std::string("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n") + kCameraMatrixYaml +
                       R"(distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.1, 0.01, 0., 0., 0. ]
)");
  const vision::CameraIntrinsics k = vision::load_intrinsics(path.string());
  EXPECT_EQ(k.image_size, cv::Size(640, 480));
  EXPECT_DOUBLE_EQ(k.camera_matrix(1, 1), 505.0);
  EXPECT_EQ(k.distortion.cols, 5);
  EXPECT_DOUBLE_EQ(k.distortion.at<double>(0), -0.1);
  std::filesystem::remove(path);
}

TEST(CameraModel, BadCalibrationFilesNameTheProblem) {
  EXPECT_NE(load_error(temp_file("missing.yml")).find("cannot be opened"), std::string::npos);

  const auto no_matrix = temp_file("no_matrix.yml");
  write_text(no_matrix, "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n");
  EXPECT_NE(load_error(no_matrix).find("camera_matrix"), std::string::npos);

  const auto no_size = temp_file("no_size.yml");
  write_text(no_size,
             std::string("%YAML:1.0\n---\n") + kCameraMatrixYaml + R"(distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ 0., 0., 0., 0. ]
)");
  EXPECT_NE(load_error(no_size).find("image_width"), std::string::npos);

  const auto garbage = temp_file("garbage.yml");
  write_text(garbage, "%YAML:1.0\n---\ncamera_matrix: [ 1, 2\n");
  EXPECT_NE(load_error(garbage).find(garbage.string()), std::string::npos);
  for (const auto& p : {no_matrix, no_size, garbage}) std::filesystem::remove(p);
}

TEST(CameraModel, LookAtPointsTheOpticalAxisAtTheTarget) {
  vision::CameraModel camera;
  camera.intrinsics = vision::CameraIntrinsics::from_horizontal_fov({1280, 720}, 1.0);
  camera.pose = vision::look_at({300, -500, 1800}, {100, 50, 0});
  const auto centre = camera.project({{100, 50, 0}});
  EXPECT_NEAR(centre[0].x, 639.5, 1e-6);
  EXPECT_NEAR(centre[0].y, 359.5, 1e-6);
  const cv::Vec3d eye = camera.camera_position_mm();
  EXPECT_NEAR(eye[0], 300, 1e-9);
  EXPECT_NEAR(eye[2], 1800, 1e-9);
  // Straight down with up = +y: arena +x is image right, arena +y is image up.
  camera.pose = vision::look_at({0, 0, 2000}, {0, 0, 0});
  const auto axes = camera.project({{0, 0, 0}, {100, 0, 0}, {0, 100, 0}});
  EXPECT_GT(axes[1].x, axes[0].x);
  EXPECT_LT(axes[2].y, axes[0].y);
  EXPECT_THROW(vision::look_at({0, 0, 1000}, {0, 0, 0}, {0, 0, 1}), std::invalid_argument);
}

TEST(CameraModel, PixelsBackProjectOntoThePlaneTheyCameFrom) {
  vision::CameraModel camera;
  camera.intrinsics = vision::CameraIntrinsics::from_horizontal_fov({1280, 720}, 1.0);
  camera.intrinsics.distortion.at<double>(0) = -0.2;
  camera.intrinsics.distortion.at<double>(1) = 0.05;
  camera.pose = vision::look_at({200, -700, 1900}, {0, 0, 0});
  const std::vector<cv::Point3d> points = {{0, 0, 80}, {-700, 400, 80}, {650, -300, 80}, {900, 450, 80}};
  const auto back = camera.pixels_to_plane(camera.project(points), 80.0);
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_LT(cv::norm(back[i] - points[i]), 0.05) << i;
}

TEST(CameraModel, FieldOfViewIsChecked) {
  EXPECT_THROW(vision::CameraIntrinsics::from_horizontal_fov({0, 720}, 1.0), std::invalid_argument);
  EXPECT_THROW(vision::CameraIntrinsics::from_horizontal_fov({1280, 720}, 0.0), std::invalid_argument);
  EXPECT_THROW(vision::CameraIntrinsics::from_horizontal_fov({1280, 720}, 3.2), std::invalid_argument);
}
