#include "ebug/vision/marker_image.h"

#include <charconv>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace ebug::basestation::vision {

namespace {

int parse_id(std::string_view item, std::string_view number, int id_count) {
  int value = -1;
  const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (error != std::errc() || end != number.data() + number.size() || number.empty()) {
    throw std::invalid_argument("marker id list: '" + std::string(item) + "' is not a number or a range a-b");
  }
  if (value < 0 || value >= id_count) {
    throw std::invalid_argument("marker id list: " + std::to_string(value) + " in '" + std::string(item) +
                                "' is outside 0.." + std::to_string(id_count - 1));
  }
  return value;
}

}  // namespace

cv::Mat marker_raster(const cv::Mat1b& cells, int cell_px) {
  if (cell_px < 1) throw std::invalid_argument("marker image: cell size must be at least 1 pixel");
  cv::Mat image;
  cv::resize(cells * 255, image, cv::Size(cells.cols * cell_px, cells.rows * cell_px), 0, 0,
             cv::INTER_NEAREST);
  return image;
}

std::string marker_svg(const cv::Mat1b& cells, double cell_mm, std::string_view caption) {
  if (!(cell_mm > 0.0)) throw std::invalid_argument("marker drawing: cell size must be positive");
  const double caption_cells = caption.empty() ? 0.0 : 1.0;
  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << cells.cols * cell_mm << "mm\" height=\""
      << (cells.rows + caption_cells) * cell_mm << "mm\" viewBox=\"0 0 " << cells.cols << ' '
      << cells.rows + caption_cells << "\" shape-rendering=\"crispEdges\">\n"
      << "<rect width=\"" << cells.cols << "\" height=\"" << cells.rows + caption_cells
      << "\" fill=\"#fff\"/>\n";
  for (int row = 0; row < cells.rows; ++row) {
    for (int col = 0; col < cells.cols;) {
      if (cells(row, col)) {
        ++col;
        continue;
      }
      int run = 1;
      while (col + run < cells.cols && !cells(row, col + run)) ++run;
      svg << "<rect x=\"" << col << "\" y=\"" << row << "\" width=\"" << run
          << "\" height=\"1\" fill=\"#000\"/>\n";
      col += run;
    }
  }
  if (!caption.empty()) {
    svg << "<text x=\"" << 0.5 * cells.cols << "\" y=\"" << cells.rows + 0.7
        << "\" font-family=\"sans-serif\" font-size=\"0.6\" text-anchor=\"middle\" fill=\"#888\">" << caption
        << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::vector<int> parse_id_list(std::string_view text, int id_count) {
  std::vector<int> ids;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item =
        text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
    const std::size_t dash = item.find('-');
    if (dash == std::string_view::npos) {
      ids.push_back(parse_id(item, item, id_count));
    } else {
      const int first = parse_id(item, item.substr(0, dash), id_count);
      const int last = parse_id(item, item.substr(dash + 1), id_count);
      if (last < first)
        throw std::invalid_argument("marker id list: range '" + std::string(item) + "' runs backwards");
      for (int id = first; id <= last; ++id) ids.push_back(id);
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return ids;
}

}  // namespace ebug::basestation::vision
