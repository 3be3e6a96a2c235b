#include "ebug/vision/apriltag_code.h"

namespace ebug::basestation::vision::apriltag {

const cv::aruco::Dictionary& dictionary_36h11() {
  static const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  return *dictionary;
}

cv::Mat1b data_grid(int id) {
  const cv::aruco::Dictionary& dict = dictionary_36h11();
  return cv::aruco::Dictionary::getBitsFromByteList(dict.bytesList.rowRange(id, id + 1), dict.markerSize);
}

}  // namespace ebug::basestation::vision::apriltag
