#include "ebug/daemon/lab_pose_source.h"

#include <stdexcept>
#include <string>

#include "ebug/daemon/camera_pose_source.h"
#include "ebug/daemon/pose_feed_source.h"
#include "ebug/vision/capture_sources.h"

namespace ebug::basestation::daemon {
namespace {

std::unique_ptr<PoseSource> make_camera(const DaemonConfig& config) {
  const tracking::CameraSettings& camera = config.arena.camera;
  vision::CameraIntrinsics intrinsics;
  try {
    intrinsics = vision::load_intrinsics(config.poses.calibration_path);
  } catch (const std::runtime_error& error) {
    throw ConfigError(config.source + ": camera.calibration_file: " + error.what());
  }
  switch (camera.source) {
    case tracking::CameraSource::kV4l2: {
      const cv::Size asked(camera.width_px, camera.height_px);
      if (asked != intrinsics.image_size) {
        throw ConfigError(config.source + ": camera.width_px, height_px: " + std::to_string(asked.width) +
                          "x" + std::to_string(asked.height) + ", but " + config.poses.calibration_path +
                          " is for " + std::to_string(intrinsics.image_size.width) + "x" +
                          std::to_string(intrinsics.image_size.height) +
                          " (calibrate at the resolution the camera runs at)");
      }
      vision::CameraSettings settings;
      settings.device = camera.device;
      settings.width = camera.width_px;
      settings.height = camera.height_px;
      settings.fps = camera.fps;
      return std::make_unique<CameraPoseSource>(
          std::make_unique<vision::CameraSource>(settings), std::move(intrinsics), config.arena,
          marker_search_settings(config), CameraPoseSource::Pacing::kLive, camera.fps);
    }
    case tracking::CameraSource::kVideoFile:
      return std::make_unique<CameraPoseSource>(
          std::make_unique<vision::VideoFileSource>(config.poses.media_path), std::move(intrinsics),
          config.arena, marker_search_settings(config), CameraPoseSource::Pacing::kFileRate, camera.fps);
    case tracking::CameraSource::kImageFolder:
      return std::make_unique<CameraPoseSource>(
          std::make_unique<vision::ImageFolderSource>(config.poses.media_path, camera.fps),
          std::move(intrinsics), config.arena, marker_search_settings(config),
          CameraPoseSource::Pacing::kFileRate, camera.fps);
    case tracking::CameraSource::kSimulated:
      break;
  }
  throw ConfigError(config.source + ": camera.source: \"sim\" is not a lab camera");
}

}  // namespace

std::unique_ptr<PoseSource> make_lab_pose_source(const DaemonConfig& config) {
  switch (config.poses.kind) {
    case PoseSourceKind::kCamera:
      return make_camera(config);
    case PoseSourceKind::kPoseFeed:
      return std::make_unique<PoseFeedSource>(config.poses.feed, config.arena.robots);
    case PoseSourceKind::kSimulated:
      break;
  }
  throw ConfigError(config.source +
                    ": tracking.source: a lab run needs source = \"camera\" or \"pose-feed\"; \"simulated\" "
                    "is the SIL world's camera");
}

}  // namespace ebug::basestation::daemon
