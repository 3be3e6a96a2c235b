// The simulated robot's pose and its exact differential-drive update. Host-only, in double: the
// harness is the reference the firmware's float arithmetic is compared against.
#ifndef EBUG_HIL_POSE_H
#define EBUG_HIL_POSE_H

namespace ebug::hil {

struct Pose {
  double x_mm = 0.0;
  double y_mm = 0.0;
  double heading_rad = 0.0;  // unwrapped (continuous); report through wrapped_heading_rad()

  float wrapped_heading_rad() const;  // (-pi, pi], via ebug::core::wrap_rad
};

// Moves `pose` along the arc that the two wheels trace when they roll `left_mm` and `right_mm` at
// constant speeds (x forward, y to the left, heading counter-clockwise). Exact for any arc, including
// straight lines and turns on the spot.
Pose integrate_arc(const Pose& pose, double left_mm, double right_mm, double track_width_mm);

}  // namespace ebug::hil

#endif
