#include "ebug/core/wall_following.h"

#include <math.h>

#include "ebug/core/angle.h"
#include "ebug/core/avoidance.h"

namespace ebug {
namespace core {

WallFollowResult wall_follow(float v_vc_mm_s, float d_error_mm, const Observation& obs,
                             const Params& params) {
  WallFollowResult result{};
  result.v_mm_s = v_vc_mm_s;
  if (!(d_error_mm > params.r_dzone_mm)) {
    return result;
  }
  const bool reversing = v_vc_mm_s < 0.0f;
  bool wall_beside = false;
  ClosingCap cap = closing_cap_none(params);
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
    const float abs_bearing_rad = fabsf(motion_frame_bearing_rad(object.bearing_rad, reversing));
    if (!(abs_bearing_rad > params.theta_side_rad) ||
        (params.wf_walls_only != 0u && object.kind == ObjectKind::kRobot)) {
      return result;  // something within R_wf lies ahead (the opening is not wide enough), or a robot
    }
    // Improved (wf_closing_cap): default run with the leader-speed feed-forward (triangle, eta 0.15, seed
    // 3): a follower wall following at V_lock with the taper 6 mm away at 66 degrees right closed in on
    // it at ~28 mm/s; the R_stop stop came with the drive still at speed, and it touched the wall.
    closing_cap_add(&cap, object.range_mm, abs_bearing_rad, params);
    wall_beside = true;
  }
  if (wall_beside) {
    result.engaged = true;
    const float v_mm_s =
        params.wf_closing_cap != 0u ? closing_cap_speed_mm_s(cap, params) : params.v_lock_mm_s;
    result.v_mm_s = reversing ? -v_mm_s : v_mm_s;
  }
  return result;
}

namespace {

constexpr float kHalfPi = 0.5f * kPi;
constexpr float kClosingMarginPerRStop = 0.1f;

}  // namespace

ClosingCap closing_cap_none(const Params& params) {
  return ClosingCap{params.r_wf_mm, 1.0f};
}

void closing_cap_add(ClosingCap* cap, float range_mm, float abs_bearing_rad, const Params& params) {
  const float off_abeam_rad = kHalfPi - abs_bearing_rad;
  const float room_mm = range_mm - kClosingMarginPerRStop * params.r_stop_mm;
  if (off_abeam_rad > 0.0f && room_mm * cap->off_abeam_rad < cap->room_mm * off_abeam_rad) {
    cap->room_mm = room_mm;  // room / off_abeam below the tightest so far (both denominators > 0)
    cap->off_abeam_rad = off_abeam_rad;
  }
}

float closing_cap_speed_mm_s(const ClosingCap& cap, const Params& params) {
  if (!(cap.room_mm > 0.0f)) {
    return 0.0f;
  }
  return params.v_lock_mm_s * cap.room_mm / (params.r_wf_mm * cap.off_abeam_rad);
}

}  // namespace core
}  // namespace ebug
