// ebug-track and ebug-markers on bad input, class by class (issue 13): non-finite and huge
// numbers, options that swallow arguments, images OpenCV refuses, unwritable outputs and a full
// disk. Each must end with a message naming the problem and the exit status --help lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "ebug/tools/output_file.h"
#include "ebug/vision/camera_model.h"
#include "ebug/vision/marker_cells.h"
#include "ebug/vision/marker_image.h"
#include "tool_test.h"

namespace {

namespace fs = std::filesystem;

constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;

// The PNG chunk CRC (ISO 3309, the same CRC-32 as zlib's).
uint32_t png_crc(const std::string& bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (const char c : bytes) {
    crc ^= static_cast<uint8_t>(c);
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string big_endian(uint32_t value) {
  return {static_cast<char>(value >> 24), static_cast<char>(value >> 16), static_cast<char>(value >> 8),
          static_cast<char>(value)};
}

// A PNG signature and a valid header chunk claiming `side` x `side` grey pixels, and no pixels.
std::string png_header_only(uint32_t side) {
  const std::string ihdr =
      "IHDR" + big_endian(side) + big_endian(side) + std::string("\x08\x00\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + big_endian(13) + ihdr + big_endian(png_crc(ihdr));
}

class TrackBadInput : public ebug::testing::ToolTest {
 protected:
  TrackBadInput() : ToolTest(EBUG_TRACK_EXE) {}
  // An arena configuration with one robot, for scan.
  std::string config() const {
    write("arena.toml",
          "[[robot]]\nid = 0\nmarker_id = 1\nmarker_size_mm = 80\nmarker_height_mm = 75\n"
          "pose = { x_mm = 300, y_mm = 500, theta_deg = 0 }\n");
    return "--config arena.toml ";
  }
  // A marker image that detect finds, made by ebug-markers' own library.
  fs::path marker_png() const {
    const cv::Mat1b cells = ebug::basestation::vision::marker_cells(
        {ebug::basestation::vision::MarkerFamily::kBch, ebug::basestation::vision::MarkerBorder::kThin}, 5,
        1);
    const fs::path path = dir() / "marker.png";
    std::vector<uchar> png;
    cv::imencode(".png", ebug::basestation::vision::marker_raster(cells, 10), png);
    write("marker.png", std::string(png.begin(), png.end()));
    return path;
  }
  // a.png, b.png and c.png: 1 x 1 pixel, readable, too small to hold a board.
  void write_tiny_pngs() const {
    std::vector<uchar> png;
    cv::imencode(".png", cv::Mat1b(1, 1, uchar{128}), png);
    for (const char* name : {"a.png", "b.png", "c.png"}) write(name, std::string(png.begin(), png.end()));
  }
};

class MarkersBadInput : public ebug::testing::ToolTest {
 protected:
  MarkersBadInput() : ToolTest(EBUG_MARKERS_EXE) {}
};

TEST_F(TrackBadInput, HelpDocumentsTheExitStatuses) {
  const ebug::testing::ToolRun r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("2 the command line is wrong"), std::string::npos) << r.out;
}

TEST_F(TrackBadInput, ScanNumbersThatAreNotFiniteOrInRangeAreRefused) {
  expect_numbers_refused("scan " + config(), "scan",
                         {
                             {"--robot 1.5", "[0 .. 254]"},
                             {"--robot 0 --eta nan", "[0 .. 1]"},
                             {"--robot 0 --r-scan-mm nan", "(0 .. 100000]"},
                             {"--robot 0 --resolution-deg nan", "(0 .. 360]"},
                             {"--robot 0 --resolution-deg inf", "(0 .. 360]"},
                             {"--robot 0 --seed -1", "[0 .. 18446744073709551615]"},
                             {"--robot 0 --seed 1e23", "[0 .. 18446744073709551615]"},
                         });
}

TEST_F(TrackBadInput, ACaptureTimeBeyondInt64IsRefusedNotWrappedToMinusOne) {
  write("frame.json", "{\"capture_time_us\": 18446744073709551615, \"markers\": []}");
  const ebug::testing::ToolRun r = run("scan " + config() + "--robot 0 --detections frame.json");
  EXPECT_EQ(r.status, kExitFailed);
  EXPECT_NE(r.err.find("capture_time_us: expected an integer"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("-1"), std::string::npos) << r.out;
}

TEST_F(TrackBadInput, ScanInputsThatAreAFolderOrADeviceAreRefusedNotReadForever) {
  const std::string arena = config();
  const ebug::testing::ToolRun folder = run("scan --config . --robot 0");
  EXPECT_EQ(folder.status, kExitUsage) << folder.err;  // CLI11's ExistingFile
  const ebug::testing::ToolRun device = run("scan --config /dev/zero --robot 0");
  EXPECT_EQ(device.status, kExitFailed) << device.err;
  EXPECT_NE(device.err.find("/dev/zero: cannot read the configuration file: not a file or a pipe (a device)"),
            std::string::npos)
      << device.err;
  const ebug::testing::ToolRun detections = run("scan " + arena + "--robot 0 --detections /dev/zero");
  EXPECT_EQ(detections.status, kExitFailed) << detections.err;
  EXPECT_NE(
      detections.err.find("/dev/zero: cannot read the detections file: not a file or a pipe (a device)"),
      std::string::npos)
      << detections.err;
}

TEST_F(TrackBadInput, FamilyTakesOneValueSoTheImagesStayImages) {
  const std::string image = marker_png().string();
  const ebug::testing::ToolRun r = run("detect --family bch " + image + " " + image);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 2) << "one detection per image: " << r.out;
  const ebug::testing::ToolRun two = run("detect --family apriltag36h11 --family bch " + image);
  EXPECT_EQ(two.status, 0) << two.err;
  EXPECT_NE(two.out.find("\"id\":5"), std::string::npos) << two.out;
}

TEST_F(TrackBadInput, AnImageOpenCvRefusesIsNamedAndTheOthersAreStillRead) {
  write("huge.png", png_header_only(100000));
  const fs::path image = marker_png();
  const ebug::testing::ToolRun r = run("detect huge.png " + image.string());
  EXPECT_EQ(r.status, kExitFailed);
  EXPECT_NE(r.err.find("ebug-track: image huge.png: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 of 2 image(s) could not be read"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("\"id\":5"), std::string::npos) << "the image after it was not read: " << r.out;
}

TEST_F(TrackBadInput, CalibrateOnATinyImageNamesItInsteadOfAnOpenCvAssertion) {
  write_tiny_pngs();
  const ebug::testing::ToolRun r = run("calibrate -o cam.yml a.png b.png c.png");
  EXPECT_EQ(r.status, kExitFailed);
  EXPECT_EQ(r.err.rfind("ebug-track: calibration image a.png: 1 x 1 pixels, cannot be searched", 0), 0u)
      << r.err;
  EXPECT_FALSE(fs::exists(dir() / "cam.yml"));
}

TEST_F(TrackBadInput, CalibrateBoardSidesAreCheckedNumbers) {
  write_tiny_pngs();
  for (const std::string squares : {"99999999999x7", "10x7x", "2x7", "10x", "nanx7", "10x7.5"}) {
    const ebug::testing::ToolRun r = run("calibrate -o cam.yml --squares " + squares + " a.png b.png c.png");
    EXPECT_EQ(r.status, kExitFailed) << squares;
    EXPECT_NE(
        r.err.find("--squares: expected COLSxROWS such as 10x7, each [3 .. 100], got '" + squares + "'"),
        std::string::npos)
        << r.err;
  }
}

TEST_F(TrackBadInput, CalibrationIsWrittenThroughTheCheckedWriter) {
  const ebug::basestation::vision::CameraIntrinsics intrinsics =
      ebug::basestation::vision::CameraIntrinsics::from_horizontal_fov(cv::Size(640, 480), 1.0);
  EXPECT_THROW(ebug::basestation::vision::save_intrinsics("/dev/full", intrinsics, 0.1),
               ebug::tools::OutputError);
  ebug::basestation::vision::save_intrinsics((dir() / "cam.yml").string(), intrinsics, 0.1);
  EXPECT_EQ(ebug::basestation::vision::load_intrinsics((dir() / "cam.yml").string()).image_size,
            cv::Size(640, 480));
}

TEST_F(TrackBadInput, AFullDiskAsStandardOutputIsAnError) {
  const fs::path image = marker_png();
  const ebug::testing::ToolRun r = run("detect " + image.string() + " >/dev/full");
  EXPECT_EQ(r.status, kExitFailed);
  EXPECT_NE(r.err.find("standard output: cannot write"), std::string::npos) << r.err;
}

TEST_F(TrackBadInput, AWrongCommandLineExitsTwo) {
  EXPECT_EQ(run("").status, kExitUsage);
  EXPECT_EQ(run("detect").status, kExitUsage);
  EXPECT_EQ(run("detect --max-errors nan x.png").status, kExitUsage);
  EXPECT_EQ(run("calibrate -o c.yml --square-mm 0 a.png").status, kExitUsage);
}

TEST_F(MarkersBadInput, HelpDocumentsTheExitStatuses) {
  const ebug::testing::ToolRun r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("2 the command line is wrong"), std::string::npos) << r.out;
}

TEST_F(MarkersBadInput, NumbersAreCheckedAndTheirRangeIsReadable) {
  expect_numbers_refused("--ids 1 --format svg", "",
                         {
                             {"--size-mm 0", "(0 .. 10000]"},
                             {"--size-mm nan", "(0 .. 10000]"},
                             {"--size-mm 1e308", "(0 .. 10000]"},
                             {"--cell-px 1.5", "[1 .. 1000]"},
                             {"--margin-cells -1", "[0 .. 20]"},
                         });
}

TEST_F(MarkersBadInput, AFullDiskIsAnErrorNamingTheFileForPngAndSvg) {
  for (const std::string format : {"png", "svg"}) {
    const fs::path target = dir() / ("bch-thin-0001." + format);
    fs::create_symlink("/dev/full", target);  // stands for a disk that fills up while writing
    const ebug::testing::ToolRun r = run("--ids 1 --format " + format);
    EXPECT_EQ(r.status, kExitFailed) << format;
    EXPECT_NE(r.err.find("bch-thin-0001." + format + ": cannot write: write: No space left on device"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "") << "a file that was not written is not listed";
    fs::remove(target);
  }
}

TEST_F(MarkersBadInput, AnUnwritableFolderIsNamed) {
  write("plain", "a file");
  const ebug::testing::ToolRun r = run("--ids 1 --out-dir plain/markers");
  EXPECT_EQ(r.status, kExitFailed);
  EXPECT_NE(r.err.find("plain/markers"), std::string::npos) << r.err;
}

TEST_F(MarkersBadInput, AFullDiskAsStandardOutputIsAnError) {
  const ebug::testing::ToolRun r = run("--ids 1 >/dev/full");
  EXPECT_EQ(r.status, kExitFailed);
  EXPECT_NE(r.err.find("standard output: cannot write"), std::string::npos) << r.err;
}

}  // namespace
