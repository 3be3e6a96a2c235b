// Calibration from rendered chessboard views recovers the simulated camera's intrinsics.
#include <gtest/gtest.h>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "ebug/vision/calibration.h"
#include "ebug/vision/sim_render.h"

namespace vision = ebug::basestation::vision;

namespace {

// A board of black squares (board mm, z = 0) on white paper, as SimShapes.
vision::SimScene chessboard_scene(const vision::CalibrationBoard& board) {
  vision::SimScene scene;
  scene.floor_grey = 235;
  for (int r = 0; r < board.squares_y; ++r) {
    for (int c = 0; c < board.squares_x; ++c) {
      if ((r + c) % 2) continue;
      const double x = c * board.square_mm;
      const double y = r * board.square_mm;
      const double s = board.square_mm;
      scene.shapes.push_back({{{x, y}, {x + s, y}, {x + s, y + s}, {x, y + s}}, 0, 25});
    }
  }
  return scene;
}

vision::CameraIntrinsics true_intrinsics() {
  vision::CameraIntrinsics k = vision::CameraIntrinsics::from_horizontal_fov({1280, 720}, 1.05);
  k.distortion.at<double>(0) = -0.15;
  k.distortion.at<double>(1) = 0.04;
  return k;
}

}  // namespace

TEST(Calibration, ChessboardViewsRecoverFocalLengthAndDistortion) {
  vision::CalibrationBoard board;  // 10 x 7 squares of 25 mm
  const vision::SimScene scene = chessboard_scene(board);
  const cv::Vec3d centre(125, 87.5, 0);
  std::vector<vision::CalibrationView> views;
  const std::vector<cv::Vec3d> eyes = {{0, 0, 420},     {150, 0, 400},    {-150, 40, 420}, {0, 160, 380},
                                       {60, -160, 400}, {-120, -90, 360}, {110, 120, 350}, {0, 0, 300}};
  const std::vector<cv::Vec3d> aims = {{0, 0, 0},  {-70, 0, 0}, {60, 0, 0},    {0, -40, 0},
                                       {0, 50, 0}, {90, 60, 0}, {-80, -40, 0}, {60, -30, 0}};
  for (std::size_t i = 0; i < eyes.size(); ++i) {
    vision::CameraModel camera{true_intrinsics(), vision::look_at(centre + eyes[i], centre + aims[i])};
    vision::RenderOptions options;
    options.blur_sigma_px = 0.7;
    options.noise_sigma = 2;
    views.push_back({"view" + std::to_string(i), vision::render(scene, camera, options)});
  }
  views.push_back({"blank", cv::Mat1b(720, 1280, 200)});

  const vision::CalibrationResult result = vision::calibrate_camera(views, board);
  EXPECT_EQ(result.used.size(), eyes.size());
  ASSERT_EQ(result.rejected.size(), 1u);
  EXPECT_EQ(result.rejected[0], "blank");
  EXPECT_LT(result.rms_reprojection_px, 0.5);
  const vision::CameraIntrinsics truth = true_intrinsics();
  EXPECT_NEAR(result.intrinsics.camera_matrix(0, 0) / truth.camera_matrix(0, 0), 1.0, 0.01);
  EXPECT_NEAR(result.intrinsics.camera_matrix(1, 1) / truth.camera_matrix(1, 1), 1.0, 0.01);
  EXPECT_NEAR(result.intrinsics.camera_matrix(0, 2), truth.camera_matrix(0, 2), 8.0);
  EXPECT_NEAR(result.intrinsics.camera_matrix(1, 2), truth.camera_matrix(1, 2), 8.0);
  EXPECT_NEAR(result.intrinsics.distortion.at<double>(0), -0.15, 0.03);
  EXPECT_EQ(result.intrinsics.image_size, cv::Size(1280, 720));
}

TEST(Calibration, TooFewUsableViewsOrMixedSizesAreErrors) {
  vision::CalibrationBoard board;
  std::vector<vision::CalibrationView> blank = {{"a", cv::Mat1b(100, 100, 200)},
                                                {"b", cv::Mat1b(100, 100, 200)}};
  EXPECT_THROW(vision::calibrate_camera(blank, board), std::runtime_error);
  blank.push_back({"c", cv::Mat1b(50, 100, 200)});
  try {
    vision::calibrate_camera(blank, board);
    ADD_FAILURE() << "mixed sizes accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("c: size differs"), std::string::npos) << e.what();
  }
  board.squares_x = 2;
  EXPECT_THROW(vision::calibrate_camera(blank, board), std::invalid_argument);
}

TEST(Calibration, CharucoViewsRecoverTheFocalLength) {
  vision::CalibrationBoard board;
  board.kind = vision::CalibrationBoard::Kind::kCharuco;
  board.squares_x = 7;
  board.squares_y = 5;
  board.square_mm = 30;
  board.marker_mm = 22;
  // The board as printed, 2 px per mm with a 15 mm white margin. Board mm: x = (column - 29.5) / 2 and
  // y = -(row - 29.5) / 2, so that the print is seen the right way round from above (z up).
  constexpr double kPxPerMm = 2.0;
  constexpr int kMarginPx = 30;
  const auto charuco =
      cv::aruco::CharucoBoard::create(board.squares_x, board.squares_y, 30.0f, 22.0f,
                                      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_5X5_1000));
  cv::Mat printed;
  charuco->draw(cv::Size(7 * 60 + 2 * kMarginPx, 5 * 60 + 2 * kMarginPx), printed, kMarginPx, 1);
  const cv::Matx33d print_to_board(1 / kPxPerMm, 0, -(kMarginPx - 0.5) / kPxPerMm, 0, -1 / kPxPerMm,
                                   (kMarginPx - 0.5) / kPxPerMm, 0, 0, 1);

  vision::CameraIntrinsics truth = vision::CameraIntrinsics::from_horizontal_fov({1280, 720}, 1.05);
  const cv::Vec3d centre(105, -75, 0);
  const std::vector<cv::Vec3d> eyes = {{0, 0, 330},   {120, 0, 320},   {-120, 40, 330},
                                       {0, 130, 300}, {60, -130, 320}, {-100, -80, 290}};
  std::vector<vision::CalibrationView> views;
  for (std::size_t i = 0; i < eyes.size(); ++i) {
    const vision::CameraModel camera{truth, vision::look_at(centre + eyes[i], centre)};
    // A plane seen by a pinhole is a homography: K [r1 r2 t] applied to board mm.
    cv::Matx33d r;
    cv::Rodrigues(camera.pose.rvec, r);
    const cv::Matx33d plane(r(0, 0), r(0, 1), camera.pose.tvec[0], r(1, 0), r(1, 1), camera.pose.tvec[1],
                            r(2, 0), r(2, 1), camera.pose.tvec[2]);
    cv::Mat view;
    cv::warpPerspective(printed, view, cv::Mat(truth.camera_matrix * plane * print_to_board),
                        truth.image_size, cv::INTER_AREA, cv::BORDER_CONSTANT, cv::Scalar(150));
    views.push_back({"charuco" + std::to_string(i), view});
  }
  const vision::CalibrationResult result = vision::calibrate_camera(views, board);
  EXPECT_EQ(result.used.size(), eyes.size());
  EXPECT_LT(result.rms_reprojection_px, 1.0);
  EXPECT_NEAR(result.intrinsics.camera_matrix(0, 0) / truth.camera_matrix(0, 0), 1.0, 0.02);
  EXPECT_NEAR(result.intrinsics.camera_matrix(1, 1) / truth.camera_matrix(1, 1), 1.0, 0.02);
}
