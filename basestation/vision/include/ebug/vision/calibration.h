// Camera intrinsics from views of a chessboard or a ChArUco board (OpenCV calib3d / aruco).
#ifndef EBUG_VISION_CALIBRATION_H
#define EBUG_VISION_CALIBRATION_H

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ebug/vision/camera_model.h"

namespace ebug::basestation::vision {

struct CalibrationBoard {
  enum class Kind { kChessboard, kCharuco };
  Kind kind = Kind::kChessboard;
  int squares_x = 10;  // squares across (a chessboard of 10 x 7 squares has 9 x 6 inner corners)
  int squares_y = 7;
  double square_mm = 25.0;
  double marker_mm = 18.0;  // ChArUco only: the ArUco marker inside a white square (DICT_5X5_1000)
};

struct CalibrationView {
  std::string name;  // file name or label, for messages
  cv::Mat image;
};

struct CalibrationResult {
  CameraIntrinsics intrinsics;
  double rms_reprojection_px = 0.0;
  std::vector<std::string> used;      // views in which the board was found
  std::vector<std::string> rejected;  // views in which it was not
};

// Throws std::runtime_error when fewer than 3 views show the board or the images differ in size.
CalibrationResult calibrate_camera(const std::vector<CalibrationView>& views, const CalibrationBoard& board);

// The board's inner corners in board mm (z = 0), row by row: what a view of the board is matched to.
std::vector<cv::Point3f> chessboard_corners_mm(const CalibrationBoard& board);

}  // namespace ebug::basestation::vision

#endif
