#include "ebug/daemon/robot_place.h"

#include <algorithm>

namespace ebug::basestation::daemon {

void FormationLeader::update(std::span<const RobotPlace> places) {
  std::vector<uint8_t> holders;
  for (const RobotPlace& place : places) {
    if (place.fp == 0) holders.push_back(place.robot_id);
  }
  auto held_before = [this](uint8_t id) {
    return std::find(holders_.begin(), holders_.end(), id) != holders_.end();
  };
  const auto taken = std::find_if_not(holders.begin(), holders.end(), held_before);
  if (taken != holders.end()) {
    id_ = *taken;
  } else if (!holders.empty() && std::find(holders.begin(), holders.end(), id_) == holders.end()) {
    id_ = holders.front();
  }
  holders_ = std::move(holders);
}

}  // namespace ebug::basestation::daemon
