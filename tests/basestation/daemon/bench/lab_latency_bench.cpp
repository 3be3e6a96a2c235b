// Lab-mode latency through the serial path (docs/performance.md, "Lab latency"): the lab run
// (LabRun on the wall clock, paced by its pose source: lab_run.h) with its real edges, a SerialRadioLink
// on a pty and a lab pose source, against the fake lab (hil::FakeLab: the SIL world behind the pty) in a
// thread of the same process, so both ends read one steady clock. Two pose sources:
//   feed     a PoseFeedSource on loopback UDP, the fake lab sending its true poses as datagrams;
//   camera   a CameraPoseSource (the lab camera's code: capture thread, marker detector, camera pose
//            fitted to four reference markers) reading images that vision's simulated camera renders
//            of the fake lab's world each time the world moves by a camera period (SIL render mode),
//            rendered in a child process of its own session (CameraDevice: a lab camera is separate
//            hardware, so its drawing is not charged to the lab run's CPU share).
// For each DRIVE_BATCH the base station writes to the serial port it takes the period's figure, and for
// the first one after a new pose (feed: a datagram sent since the last; camera: a detection frame queued
// since the last) the ages:
//   pose_age_ms   from the newest pose that reached the base station before the control period began
//                 (feed: the datagram's sending; camera: the rendered image handed to the pose source,
//                 so marker detection is inside it) to the DRIVE_BATCH's write(2) returning;
//   ready_age_ms  camera: from the newest detection frame the capture thread queued (markers found) to
//                 that write, the loop's part; feed: the same as pose_age_ms;
//   period_ms     from the control period's start (LabRun::poll) to that write: the pipeline alone.
// For the camera also how many images its marker search read whole and how many window searches missed
// a marker (image_pose_reader.h: the others are searched in windows around the robots and references).
// Prints one JSON object (median, 95th percentile, max per source and robot count) on stdout. Run the
// release build: build/release/bin/lab_latency_bench [SECONDS_PER_RUN].
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../open_course.h"
#include "ebug/daemon/camera_pose_source.h"
#include "ebug/daemon/coordinator_check.h"
#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/image_pose_reader.h"
#include "ebug/daemon/lab_clock.h"
#include "ebug/daemon/lab_edges.h"
#include "ebug/daemon/lab_run.h"
#include "ebug/daemon/pose_feed_source.h"
#include "ebug/daemon/rendered_camera.h"
#include "ebug/daemon/scenario_world.h"
#include "ebug/hil/fake_lab.h"
#include "ebug/protocol/xbee_frame.h"
#include "ebug/protocol/xbee_parser.h"
#include "ebug/vision/frame_source.h"
#include "ebug/vision/sim_render.h"

namespace {

using namespace ebug::basestation::daemon;
using Steady = std::chrono::steady_clock;

double ms_since(Steady::time_point from, Steady::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

DaemonConfig open_course(int robots) {
  DaemonConfig config = ebug::basestation::daemon::testing::open_course(robots);
  config.run.lab.missing_robot = MissingRobotPolicy::kStop;
  return config;
}

// The serial link, noting when a broadcast TX request (the DRIVE_BATCH: the only broadcast of a
// running offboard period) has been written.
class TimedLink : public ebug::hil::RadioLink {
 public:
  explicit TimedLink(ebug::hil::RadioLink& inner) : inner_(inner) {
    ebug::protocol::xbee_parser_init(
        &parser_, ebug::protocol::ApiMode::kEscaped,
        [](void* context, const uint8_t* data, uint16_t length) {
          ebug::protocol::XbeeFrame frame;
          if (ebug::protocol::frame_decode(data, length, &frame) == ebug::protocol::Error::kOk &&
              frame.type == ebug::protocol::FrameType::kZbTxRequest &&
              ebug::protocol::address64_equal(frame.address64, ebug::protocol::address64_broadcast()))
            static_cast<TimedLink*>(context)->broadcast_ = true;
        },
        nullptr, this);
  }
  void write(std::span<const uint8_t> bytes) override {
    broadcast_ = false;
    ebug::protocol::xbee_parser_feed_bytes(&parser_, bytes.data(), bytes.size());
    inner_.write(bytes);
    if (broadcast_) written_at.push_back(Steady::now());
  }
  std::vector<uint8_t> read() override { return inner_.read(); }
  std::vector<Steady::time_point> written_at;

 private:
  ebug::hil::RadioLink& inner_;
  ebug::protocol::XbeeParser parser_{};
  bool broadcast_ = false;
};

struct Figures {
  double median_ms = 0, p95_ms = 0, max_ms = 0;
};

Figures figures_of(std::vector<double> values) {
  Figures out;
  if (values.empty()) return out;
  std::sort(values.begin(), values.end());
  out.median_ms = values[values.size() / 2];
  out.p95_ms = values[std::min(values.size() - 1, values.size() * 95 / 100)];
  out.max_ms = values.back();
  return out;
}

std::string json_of(const Figures& f) {
  char text[160];
  std::snprintf(text, sizeof text, "{\"median_ms\": %.3f, \"p95_ms\": %.3f, \"max_ms\": %.3f}", f.median_ms,
                f.p95_ms, f.max_ms);
  return text;
}

// The funnel arena's size (2 m x 1 m, a 1320 x 720 image) for 3 robots; 16 robots in a triangle need
// more floor, and the camera run gives them 3.6 m x 3.2 m (2280 x 2040 px). Their leader starts 100 mm
// below the middle: centred, the rearmost robot stood 100 mm from the top-left reference marker, and
// its marker, 75 mm up and seen from the middle of the arena, overlapped the reference's white margin
// in the image, so that it was never found (and the camera's search never left the whole image).
DaemonConfig camera_course(int robots) {
  DaemonConfig config = default_daemon_config();
  config.course.funnel_gap_mm.reset();
  const bool large = robots > 3;
  config.course.arena_length_mm = large ? 3600.0 : 2000.0;
  config.course.arena_width_mm = large ? 3200.0 : 1000.0;
  config.course.exit_x_mm = config.course.arena_length_mm - 200.0;
  config.course.leader_start = ebug::core::PlanarPose{
      large ? 2000.0 : 900.0, 0.5 * config.course.arena_width_mm - (large ? 100.0 : 0.0), 0.0};
  config.course.destination_mm = ebug::basestation::tracking::Vec2{config.course.arena_length_mm - 100.0,
                                                                   0.5 * config.course.arena_width_mm};
  config.run.robots = robots;
  config.run.lab.missing_robot = MissingRobotPolicy::kStop;
  return config;
}

// Four reference markers near the arena's corners, for the camera's pose (as a lab has them).
void add_references(DaemonConfig* config) {
  const double l = config->course.arena_length_mm, w = config->course.arena_width_mm;
  const ebug::core::PlanarPose corners[] = {
      {60, 60, 0}, {l - 60, 60, 0}, {60, w - 60, 0}, {l - 60, w - 60, 0}};
  for (int i = 0; i < 4; ++i) {
    ebug::basestation::tracking::ReferenceMarker reference;
    reference.marker_id = static_cast<uint16_t>(4000 + i);
    reference.pose = corners[i];
    reference.size_mm = 80.0;
    config->arena.references.push_back(reference);
  }
}

// The image the rendered SIL camera takes of the robots at `bodies` (configuration order) and the
// references.
cv::Mat render_lab_image(const DaemonConfig& config, const ebug::basestation::vision::CameraModel& camera,
                         const std::vector<ebug::core::PlanarPose>& bodies) {
  const ebug::basestation::vision::MarkerKind kind = marker_kind(config.arena.camera);
  ebug::basestation::vision::SimScene scene =
      robots_scene(config.arena.robots, bodies, kind, 0.5 * config.arena.scan.body_diameter_mm);
  for (const ebug::basestation::tracking::ReferenceMarker& reference : config.arena.references) {
    ebug::basestation::vision::SimMarker marker;
    marker.kind = kind;
    marker.id = reference.marker_id;
    marker.pose = reference.pose;
    marker.side_mm = reference.size_mm;
    scene.markers.push_back(marker);
  }
  return ebug::basestation::vision::render(scene, camera, rendered_camera_options());
}

DaemonConfig camera_run_config(int robots) {
  DaemonConfig config = camera_course(robots);
  add_references(&config);
  finalize_daemon_config(&config);
  return config;
}

void write_all(int fd, const void* data, size_t size) {
  const auto* bytes = static_cast<const uint8_t*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(std::string("camera device: write: ") + std::strerror(errno));
    bytes += n, size -= static_cast<size_t>(n);
  }
}

// false at the end of the stream (the other side closed it before the first byte).
bool read_all(int fd, void* data, size_t size) {
  auto* bytes = static_cast<uint8_t*>(data);
  const size_t wanted = size;
  while (size > 0) {
    const ssize_t n = ::read(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n == 0 && size == wanted) return false;
    if (n <= 0) throw std::runtime_error("camera device: the stream broke off");
    bytes += n, size -= static_cast<size_t>(n);
  }
  return true;
}

// The renderer as a camera of its own: a real lab camera is separate hardware, and its images cost the
// base station nothing until they are delivered, whereas the SIL renderer draws a 2280 x 2040 image of
// 16 robots in about 20 ms of CPU. So that this CPU does not count against the lab run (on Linux, with
// autogroup scheduling, a process's threads share one fair share of the CPU with the process's session),
// the renderer runs in a child process of this binary (`lab_latency_bench --camera-device ROBOTS FD`) in
// a session of its own: asked with the robots' poses on a pipe, it draws the image into shared memory
// (the memfd FD) and answers with one byte; the capture thread copies the image out, as a camera
// driver's buffer is copied.
class CameraDevice {
 public:
  CameraDevice(int robots, cv::Size size) : size_(size), bytes_(static_cast<size_t>(size.area())) {
    memfd_ = ::memfd_create("ebug-lab-latency-camera", 0);
    if (memfd_ < 0 || ::ftruncate(memfd_, static_cast<off_t>(bytes_)) != 0)
      throw std::runtime_error(std::string("camera device: memfd: ") + std::strerror(errno));
    void* mapped = ::mmap(nullptr, bytes_, PROT_READ, MAP_SHARED, memfd_, 0);
    if (mapped == MAP_FAILED)
      throw std::runtime_error(std::string("camera device: mmap: ") + std::strerror(errno));
    image_ = static_cast<const uint8_t*>(mapped);
    int to_child[2], from_child[2];
    if (::pipe2(to_child, O_CLOEXEC) != 0 || ::pipe2(from_child, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("camera device: pipe: ") + std::strerror(errno));
    const std::string robots_text = std::to_string(robots), fd_text = std::to_string(memfd_);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error(std::string("camera device: fork: ") + std::strerror(errno));
    if (pid_ == 0) {  // only async-signal-safe calls until exec
      ::setsid();
      ::dup2(to_child[0], 0);
      ::dup2(from_child[1], 1);
      ::fcntl(memfd_, F_SETFD, 0);  // kept across exec (memfd_create without MFD_CLOEXEC: already)
      char* const args[] = {const_cast<char*>("lab_latency_bench"), const_cast<char*>("--camera-device"),
                            const_cast<char*>(robots_text.c_str()), const_cast<char*>(fd_text.c_str()),
                            nullptr};
      ::execv("/proc/self/exe", args);
      ::_exit(127);
    }
    ::close(to_child[0]);
    ::close(from_child[1]);
    to_child_ = to_child[1];
    from_child_ = from_child[0];
  }
  ~CameraDevice() {
    ::close(to_child_);  // the child ends at the end of its input
    ::close(from_child_);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    ::munmap(const_cast<uint8_t*>(image_), bytes_);
    ::close(memfd_);
  }
  CameraDevice(const CameraDevice&) = delete;
  CameraDevice& operator=(const CameraDevice&) = delete;

  // Blocks until the device has drawn the image.
  cv::Mat take(const std::vector<ebug::core::PlanarPose>& bodies) {
    const uint32_t count = static_cast<uint32_t>(bodies.size());
    write_all(to_child_, &count, sizeof count);
    for (const ebug::core::PlanarPose& body : bodies) {
      const double pose[3] = {body.x_mm, body.y_mm, body.theta_rad};
      write_all(to_child_, pose, sizeof pose);
    }
    uint8_t done = 0;
    if (!read_all(from_child_, &done, 1) || done != 1) throw std::runtime_error("camera device: no image");
    return cv::Mat(size_, CV_8U, const_cast<uint8_t*>(image_)).clone();
  }

 private:
  cv::Size size_;
  size_t bytes_;
  int memfd_ = -1;
  const uint8_t* image_ = nullptr;
  pid_t pid_ = -1;
  int to_child_ = -1, from_child_ = -1;
};

// The child's side: renders until its input ends.
int camera_device_main(int robots, int memfd) {
  const DaemonConfig config = camera_run_config(robots);
  const ebug::basestation::vision::CameraModel camera = overhead_camera(config.course);
  const size_t bytes = static_cast<size_t>(camera.intrinsics.image_size.area());
  void* mapped = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, memfd, 0);
  if (mapped == MAP_FAILED) {
    std::fprintf(stderr, "lab_latency_bench --camera-device: mmap: %s\n", std::strerror(errno));
    return 1;
  }
  for (;;) {
    uint32_t count = 0;
    if (!read_all(0, &count, sizeof count)) return 0;
    if (count > 64) throw std::runtime_error("camera device: more robots than a run has");
    std::vector<ebug::core::PlanarPose> bodies(count);
    for (ebug::core::PlanarPose& body : bodies) {
      double pose[3];
      if (!read_all(0, pose, sizeof pose)) throw std::runtime_error("camera device: poses cut short");
      body = ebug::core::PlanarPose{pose[0], pose[1], pose[2]};
    }
    const cv::Mat image = render_lab_image(config, camera, bodies);
    if (!image.isContinuous() || image.total() != bytes || image.type() != CV_8U)
      throw std::runtime_error("camera device: the rendered image is not the camera's size");
    std::memcpy(mapped, image.data, bytes);
    const uint8_t done = 1;
    write_all(1, &done, 1);
  }
}

// The overhead camera of the rendered SIL camera, as a frame source: each time the fake lab's world has
// moved by a camera period (the fake lab's sampler hands the bodies over) the camera device renders the
// robots and the references, and read() returns the image, noting when it did.
class RenderedLabCamera : public ebug::basestation::vision::FrameSource {
 public:
  explicit RenderedLabCamera(const DaemonConfig& config)
      : config_(config),
        camera_(overhead_camera(config.course)),
        device_(static_cast<int>(config.arena.robots.size()), camera_.intrinsics.image_size) {}

  const ebug::basestation::vision::CameraModel& camera() const { return camera_; }
  // From the fake lab's thread.
  void world_moved(const std::vector<ebug::hil::PoseFeedEntry>& bodies) {
    std::vector<ebug::core::PlanarPose> poses;
    for (const ebug::basestation::tracking::RobotSpec& robot : config_.arena.robots) {
      for (const ebug::hil::PoseFeedEntry& body : bodies) {
        if (body.id == robot.robot_id)
          poses.push_back(ebug::core::PlanarPose{body.x_mm, body.y_mm, body.theta_rad});
      }
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      bodies_ = std::move(poses);
      fresh_ = true;
    }
    moved_.notify_all();
  }
  bool read(ebug::basestation::vision::Frame& frame) override {
    std::vector<ebug::core::PlanarPose> bodies;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      // The world stands still only once the fake lab has stopped: then the camera ends.
      if (!moved_.wait_for(lock, std::chrono::seconds(1), [this] { return fresh_; })) return false;
      fresh_ = false;
      bodies = bodies_;
    }
    try {
      frame.image = device_.take(bodies);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "lab_latency_bench: %s\n", error.what());
      return false;  // the camera ends
    }
    const Steady::time_point now = Steady::now();
    frame.timestamp_us =
        std::chrono::duration_cast<std::chrono::microseconds>(now.time_since_epoch()).count();
    frame.sequence = sequence_++;
    delivered_ns = now.time_since_epoch().count();
    return true;
  }
  ebug::basestation::vision::FrameSourceStats stats() const override { return {sequence_, 0}; }
  std::string describe() const override { return "rendered overhead camera of the fake lab"; }

  std::atomic<int64_t> delivered_ns{0};

 private:
  const DaemonConfig& config_;
  ebug::basestation::vision::CameraModel camera_;
  CameraDevice device_;
  std::mutex mutex_;
  std::condition_variable moved_;
  std::vector<ebug::core::PlanarPose> bodies_;
  bool fresh_ = false;
  uint64_t sequence_ = 0;
};

enum class Source { kFeed, kCamera };

std::string run(Source source, int robots, double seconds) {
  const bool camera_run = source == Source::kCamera;
  DaemonConfig config = camera_run ? camera_run_config(robots) : open_course(robots);
  if (!camera_run) finalize_daemon_config(&config);
  ArenaContacts contacts = arena_contacts(config);
  const std::unique_ptr<ebug::hil::SilWorld> world = make_sil_world(config, &contacts);

  const std::filesystem::path link =
      std::filesystem::temp_directory_path() / ("ebug-lab-latency-" + std::to_string(::getpid()));
  PoseFeedSettings feed_settings;                           // 127.0.0.1, a port of the system's choice
  PoseFeedSource feed(feed_settings, config.arena.robots);  // the camera run sends it datagrams it ignores
  std::optional<RenderedLabCamera> renderer;                // the camera run's, with its camera device
  if (camera_run) renderer.emplace(config);

  std::atomic<int64_t> newest_sent_ns{0};
  ebug::hil::FakeLabSettings lab_settings;
  lab_settings.link_path = link;
  lab_settings.pose_feed = ebug::hil::parse_host_port("127.0.0.1:" + std::to_string(feed.port()));
  lab_settings.pose_period_ms = config.sil.camera.frame_period_ms;
  ebug::hil::FakeLab fake_lab(*world, lab_settings, [&](const ebug::hil::SilWorld& sil) {
    if (camera_run) renderer->world_moved(ebug::hil::body_poses(sil));
    std::vector<ebug::hil::PoseFeedEntry> poses = true_marker_poses(config, sil);
    newest_sent_ns = Steady::now().time_since_epoch().count();  // sent right after this returns
    return poses;
  });
  ebug::hil::FakeLabRequests requests;
  std::thread lab_thread([&] { fake_lab.run(requests); });
  struct Joined {  // the fake lab's thread ends on every way out
    ebug::hil::FakeLabRequests& requests;
    std::thread& thread;
    ~Joined() {
      requests.stop = true;
      thread.join();
    }
  } joined{requests, lab_thread};

  // The camera's frames go through the lab camera's code; the renderer is owned by the fake lab's
  // side, so the source gets a forwarding frame source.
  struct Forward : ebug::basestation::vision::FrameSource {
    RenderedLabCamera& camera;
    explicit Forward(RenderedLabCamera& c) : camera(c) {}
    bool read(ebug::basestation::vision::Frame& frame) override { return camera.read(frame); }
    ebug::basestation::vision::FrameSourceStats stats() const override { return camera.stats(); }
    std::string describe() const override { return camera.describe(); }
  };
  std::unique_ptr<CameraPoseSource> camera;
  if (camera_run) {
    camera = std::make_unique<CameraPoseSource>(
        std::make_unique<Forward>(*renderer), renderer->camera().intrinsics, config.arena,
        marker_search_settings(config), CameraPoseSource::Pacing::kLive,
        1000.0 / config.sil.camera.frame_period_ms);
  }
  PoseSource& poses = camera_run ? static_cast<PoseSource&>(*camera) : feed;
  std::atomic<int64_t>& newest_ns = camera_run ? renderer->delivered_ns : newest_sent_ns;

  RadioPortSettings port;
  port.port = link.string();
  config.radio = port;
  config.poses.kind = camera_run ? PoseSourceKind::kCamera : PoseSourceKind::kPoseFeed;  // made above
  WallClock clock;
  LabRadio radio = open_lab_radio(config, clock);
  TimedLink timed(*radio.link);
  LabRun lab(config, poses, timed, nullptr, clock);
  apply_coordinator(config, radio.coordinator, lab.base_station().links());

  std::vector<double> pose_age_ms, period_ms, ready_age_ms;
  Steady::time_point last_ready{};  // of the last DRIVE_BATCH measured
  const Steady::time_point begun = Steady::now();
  const auto end = begun + std::chrono::duration<double>(seconds);
  while (Steady::now() < end && lab.phase() != LabPhase::kEnded) {
    lab.wait();
    const Steady::time_point started = Steady::now();
    const Steady::time_point newest{Steady::duration(newest_ns.load())};
    const Steady::time_point ready = camera ? camera->newest_queued() : newest;
    timed.written_at.clear();
    lab.poll();
    if (lab.phase() != LabPhase::kRunning || timed.written_at.empty()) continue;
    period_ms.push_back(ms_since(started, timed.written_at.front()));
    // The ages count for the first DRIVE_BATCH after a new pose: one that came with no new pose (a
    // period the pose source did not start) leads from no pose.
    if (ready.time_since_epoch().count() == 0 || ready == last_ready) continue;
    last_ready = ready;
    pose_age_ms.push_back(ms_since(newest, timed.written_at.front()));
    ready_age_ms.push_back(ms_since(ready, timed.written_at.front()));
  }
  const char* name = camera_run ? "camera" : "feed";
  if (lab.phase() == LabPhase::kStartup || period_ms.empty())
    throw std::runtime_error(std::string(name) + ", " + std::to_string(robots) +
                             " robots: the lab run never ran a period");

  // The serial line's load: bytes each way per second of the run, against what 115200 baud 8N1 carries
  // (10 bits a byte). A pty has no line rate, so this is the load the run puts on a real line.
  const double run_s = ms_since(begun, Steady::now()) / 1000.0;
  const SerialLinkCounters& counters = radio.link->counters();
  const double line_bytes_s = 115200.0 / 10.0;
  const double busier_bytes = static_cast<double>(std::max(counters.bytes_written, counters.bytes_read));
  // The camera's marker search: images searched whole (the first, a marker missing, every 50th) and in
  // windows (image_pose_reader.h).
  const MarkerSearchStats search = camera ? camera->stats().search : MarkerSearchStats{};
  char head[640];
  std::snprintf(head, sizeof head,
                "{\"source\": \"%s\", \"robots\": %d, \"control_period_ms\": %u, \"pose_period_ms\": %u, "
                "\"images\": %llu, \"images_searched_whole\": %llu, \"window_misses\": %llu, "
                "\"drive_batches\": %zu, \"after_new_pose\": %zu, \"pose_started_periods\": %llu, "
                "\"to_coordinator_bytes_s\": %.0f, \"from_coordinator_bytes_s\": %.0f, "
                "\"line_share_115200\": %.4f, ",
                name, robots, config.run.control_period_ms, lab_settings.pose_period_ms,
                static_cast<unsigned long long>(search.images), static_cast<unsigned long long>(search.whole),
                static_cast<unsigned long long>(search.window_misses), period_ms.size(), pose_age_ms.size(),
                static_cast<unsigned long long>(lab.pose_started_periods()),
                static_cast<double>(counters.bytes_written) / run_s,
                static_cast<double>(counters.bytes_read) / run_s, busier_bytes / run_s / line_bytes_s);
  // The first DRIVE_BATCH after a new pose: the lab run's first frame-paced period (lab_run.h).
  char first[64];
  std::snprintf(first, sizeof first, "\"first_pose_age_ms\": %.3f, ",
                pose_age_ms.empty() ? 0.0 : pose_age_ms.front());
  return std::string(head) + first + "\"pose_age\": " + json_of(figures_of(pose_age_ms)) +
         ", \"ready_age\": " + json_of(figures_of(ready_age_ms)) +
         ", \"period\": " + json_of(figures_of(period_ms)) + "}";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--camera-device") {  // the child of CameraDevice
    try {
      return camera_device_main(std::atoi(argv[2]), std::atoi(argv[3]));
    } catch (const std::exception& error) {
      std::fprintf(stderr, "lab_latency_bench --camera-device: %s\n", error.what());
      return 1;
    }
  }
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  if (!(seconds > 0.0 && seconds <= 600.0)) {
    std::fprintf(stderr, "lab_latency_bench: SECONDS_PER_RUN must be in (0 .. 600]\n");
    return 2;
  }
  try {
    std::string runs;
    for (const Source source : {Source::kFeed, Source::kCamera}) {
      for (const int robots : {3, 16}) runs += (runs.empty() ? "" : ", ") + run(source, robots, seconds);
    }
    std::printf("{\"serial\": \"pty\", \"runs\": [%s]}\n", runs.c_str());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "lab_latency_bench: %s\n", error.what());
    return 1;
  }
  return 0;
}
