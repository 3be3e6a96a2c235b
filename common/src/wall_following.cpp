#include "ebug/core/wall_following.h"

#include <math.h>

#include "ebug/core/avoidance.h"
#include "ebug/core/escape.h"

namespace ebug {
namespace core {

WallFollowResult wall_follow(float v_vc_mm_s, float d_error_mm, const Observation& obs, const Params& params,
                             bool escaping) {
  WallFollowResult result{};
  result.v_mm_s = v_vc_mm_s;
  if (!(d_error_mm > params.r_dzone_mm)) {
    return result;
  }
  const bool reversing = v_vc_mm_s < 0.0f;
  bool wall_beside = false;
  for (uint8_t i = 0; i < obs.object_count; ++i) {
    const SensedObject& object = obs.objects[i];
    if (!(object.range_mm < params.r_wf_mm)) {
      continue;  // R_stop < R_wf (params_validate), so this skips the far objects with one comparison
    }
    if (object.range_mm < params.r_stop_mm) {
      return result;  // inside the safety margin: no forced motion
    }
    // Improved (wf_walls_only): a robot is no wall. Two robots each following the other at V_lock on
    // converging headings close in faster than eq. 12 would let them; within R_wf of a robot, eqs. 9-15
    // keep the speed.
    if (!(fabsf(motion_frame_bearing_rad(object.bearing_rad, reversing)) > params.theta_side_rad) ||
        (params.wf_walls_only != 0u && object.kind == ObjectKind::kRobot)) {
      return result;  // something within R_wf lies ahead (the opening is not wide enough), or a robot
    }
    wall_beside = true;
  }
  if (wall_beside) {
    result.engaged = true;
    // Improved (wf_closing_cap): default run with the leader-speed feed-forward (triangle, eta 0.15, seed
    // 3): a follower wall following at V_lock with the taper 6 mm away at 66 degrees right closed in on
    // it at ~28 mm/s; the R_stop stop came with the drive still at speed, and it touched the wall.
    const float v_mm_s = params.wf_closing_cap != 0u && !escaping
                             ? closing_speed_cap_mm_s(obs, params, reversing, nullptr)
                             : params.v_lock_mm_s;
    result.v_mm_s = reversing ? -v_mm_s : v_mm_s;
  }
  return result;
}

}  // namespace core
}  // namespace ebug
