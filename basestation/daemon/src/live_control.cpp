#include "ebug/daemon/live_control.h"

#include <cstdint>
#include <cstdio>
#include <span>
#include <string_view>

#include "ebug/daemon/daemon_config.h"

namespace ebug::basestation::daemon {
namespace {

// The bytes a terminal sends for the key (keyboard_leader.h), so that the page and the terminal
// drive the leader through the same steps.
std::string_view terminal_bytes(const std::string& key) {
  if (key == "up") return "\x1b[A";
  if (key == "down") return "\x1b[B";
  if (key == "right") return "\x1b[C";
  if (key == "left") return "\x1b[D";
  if (key == "space") return " ";
  return {};
}

}  // namespace

std::string LiveControl::apply(const LiveCommand& command, LabRun& lab) {
  if (command.kind != LiveCommandKind::kStop) return apply_to(command, lab.base_station());
  const bool again = lab.phase() == LabPhase::kStopping;
  lab.request_stop();
  return again ? "stop requested (live view): ending at once"
               : "stop requested (live view): stopping the robots; a second stop ends at once";
}

std::string LiveControl::apply(const LiveCommand& command, ArenaSim& sim) {
  if (command.kind != LiveCommandKind::kStop) return apply_to(command, sim.base_station());
  const bool again = sim.stopping();
  sim.request_stop();
  return again ? "stop requested (live view): already stopping"
               : "stop requested (live view): STOP broadcast to every robot, the SIL run ends";
}

std::string LiveControl::apply_to(const LiveCommand& command, BaseStation& station) {
  switch (command.kind) {
    case LiveCommandKind::kStop:
      break;  // the caller's
    case LiveCommandKind::kPause:
      paused_ = true;
      station.set_leader_drive(LeaderDrive{});
      return "paused (live view): the leader stands";
    case LiveCommandKind::kResume:
      paused_ = false;
      station.set_leader_drive(keys_drive_ ? std::optional<LeaderDrive>(keys_.drive()) : std::nullopt);
      return keys_drive_ ? "resumed (live view): the leader on its keys"
                         : "resumed (live view): the leader on the course";
    case LiveCommandKind::kKey: {
      const std::string_view bytes = terminal_bytes(command.key);
      if (bytes.empty()) return "live view: unknown key \"" + command.key + "\" ignored";
      keys_.feed(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
      keys_drive_ = true;
      if (!paused_) station.set_leader_drive(keys_.drive());
      char drive[96];
      std::snprintf(drive, sizeof drive, "leader (live view): %.0f mm/s, %.2f rad/s%s",
                    static_cast<double>(keys_.drive().v_mm_s), static_cast<double>(keys_.drive().omega_rad_s),
                    paused_ ? " (paused; it moves on Resume)" : "");
      return drive;
    }
    case LiveCommandKind::kShape:
      if (!station.request_shape(command.shape))
        return "live view: the shape cannot change in onboard mode (it is the robots' CONFIG)";
      return std::string("shape (live view): ") + shape_option_name(command.shape) + ", FPs assigned again";
  }
  return "live view: unknown command";
}

}  // namespace ebug::basestation::daemon
