// The command-line tools as a user runs them: ebug-markers writes images, ebug-track detect reads them.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ebug/vision/grid_decoder.h"
#include "ebug/vision/sim_render.h"
#include "sim_fixtures.h"

namespace vision = ebug::basestation::vision;
namespace fs = std::filesystem;

namespace {

struct CommandResult {
  int status = -1;
  std::string out;
  std::string err;
};

class Cli : public testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("ebug_cli_" + std::to_string(::getpid()) + "_" +
                                              testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  CommandResult run(const std::string& command) const {
    const fs::path err_file = dir / "stderr.txt";
    CommandResult r;
    FILE* pipe = ::popen((command + " 2>" + err_file.string()).c_str(), "r");
    if (pipe == nullptr) return r;
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
    const int raw = ::pclose(pipe);
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::ifstream in(err_file);
    r.err.assign(std::istreambuf_iterator<char>(in), {});
    return r;
  }
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

const std::string kMarkers = EBUG_MARKERS_EXE;
const std::string kTrack = EBUG_TRACK_EXE;

}  // namespace

TEST_F(Cli, MarkersWritesOneFilePerIdAndDetectReadsThemBack) {
  const CommandResult made = run(kMarkers + " --ids 7,1550-1551 --cell-px 10 --out-dir " + dir.string());
  ASSERT_EQ(made.status, 0) << made.err;
  const auto files = lines_of(made.out);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(fs::path(files[0]).filename(), "bch-thin-0007.png");

  const CommandResult found = run(kTrack + " detect " + files[0] + " " + files[1] + " " + files[2]);
  ASSERT_EQ(found.status, 0) << found.err;
  const auto lines = lines_of(found.out);
  ASSERT_EQ(lines.size(), 3u);
  const std::vector<int> ids = {7, 1550, 1551};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto j = nlohmann::ordered_json::parse(lines[i]);
    std::vector<std::string> keys;
    for (const auto& item : j.items()) keys.push_back(item.key());
    EXPECT_EQ(keys, (std::vector<std::string>{"image", "family", "id", "corners", "center", "errors",
                                              "ambiguous"}));
    EXPECT_EQ(j["image"], files[i]);
    EXPECT_EQ(j["family"], "bch");
    EXPECT_EQ(j["id"], ids[i]);
    EXPECT_EQ(j["errors"], 0);
    EXPECT_EQ(j["ambiguous"], vision::bch_rotation_distance(ids[i]) <= 4);  // 7 and 1550 are, 1551 is not
    // The black square spans pixels 10..89 of the 100 px image: its outline is at 9.5 and 89.5.
    const std::vector<std::vector<double>> corners = j["corners"];
    const std::vector<std::vector<double>> expected = {{9.5, 9.5}, {89.5, 9.5}, {89.5, 89.5}, {9.5, 89.5}};
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(corners[k][0], expected[k][0], 0.2);
      EXPECT_NEAR(corners[k][1], expected[k][1], 0.2);
    }
  }
}

TEST_F(Cli, MarkersWritesSvgAndAprilTags) {
  const CommandResult made =
      run(kMarkers + " --family apriltag36h11 --format svg --size-mm 80 --ids 3 --out-dir " + dir.string());
  ASSERT_EQ(made.status, 0) << made.err;
  std::ifstream svg(dir / "apriltag36h11-0003.svg");
  std::string text((std::istreambuf_iterator<char>(svg)), {});
  EXPECT_NE(text.find("width=\"100mm\""),
            std::string::npos);  // 8 cells of 10 mm plus the 1-cell margin each side
}

TEST_F(Cli, DetectFindsRenderedMarkersAndFailsOnUnreadableFiles) {
  const vision::CameraModel camera = vision::testing::overhead_camera(10);
  vision::testing::GridSpec spec;
  spec.side_mm = vision::testing::side_for_pixels(camera, 50);
  const vision::SimScene scene = vision::testing::marker_grid(spec);
  const fs::path image = dir / "frame.png";
  ASSERT_TRUE(cv::imwrite(image.string(), vision::render(scene, camera)));
  std::ofstream(dir / "broken.png") << "not a png";

  const CommandResult r = run(kTrack + " detect " + image.string() + " " + (dir / "broken.png").string() +
                              " " + (dir / "absent.png").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("broken.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("absent.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 of 3"), std::string::npos) << r.err;
  const auto lines = lines_of(r.out);
  EXPECT_EQ(lines.size(), scene.markers.size());
  for (const auto& line : lines) {
    const auto j = nlohmann::json::parse(line);
    bool known = false;
    for (const auto& m : scene.markers) known = known || m.id == j["id"].get<int>();
    EXPECT_TRUE(known) << line;
  }
}

TEST_F(Cli, BadArgumentsExitNonZeroWithTheReason) {
  CommandResult r = run(kMarkers + " --ids 4096 --out-dir " + dir.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("4096"), std::string::npos) << r.err;
  r = run(kMarkers + " --ids 1 --family qr --out-dir " + dir.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("qr"), std::string::npos) << r.err;
  r = run(kTrack + " detect");
  EXPECT_NE(r.status, 0);
  r = run(kTrack + " calibrate -o " + (dir / "cam.yml").string() + " --squares 10by7 x.png");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("x.png"), std::string::npos) << r.err;
  r = run(kTrack + " --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("detect"), std::string::npos);
  EXPECT_NE(r.out.find("calibrate"), std::string::npos);
}
