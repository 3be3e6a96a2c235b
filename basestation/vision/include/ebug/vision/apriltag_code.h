// AprilTag 36h11 through OpenCV aruco's predefined dictionary (1 = white cell).
#ifndef EBUG_VISION_APRILTAG_CODE_H
#define EBUG_VISION_APRILTAG_CODE_H

#include <opencv2/aruco/dictionary.hpp>
#include <opencv2/core/mat.hpp>

namespace ebug::basestation::vision::apriltag {

const cv::aruco::Dictionary& dictionary_36h11();

// The 6x6 data grid of tag `id`, printed orientation.
cv::Mat1b data_grid(int id);

}  // namespace ebug::basestation::vision::apriltag

#endif
