// Exact ray hits against the shapes of the arena. Rays start at `origin` with a unit `direction`;
// a hit is the distance along the ray to the first boundary point, 0 when the origin is inside.
#ifndef EBUG_TRACKING_RAY_CAST_H
#define EBUG_TRACKING_RAY_CAST_H

#include <optional>

#include "ebug/tracking/pose.h"

namespace ebug::basestation::tracking {

std::optional<double> ray_hit_circle(const Vec2& origin, const Vec2& direction, const Vec2& center,
                                     double radius);

// Segment a-b; a ray running along the segment's own line counts as a miss (the neighbouring edges of a
// polygon catch it).
std::optional<double> ray_hit_segment(const Vec2& origin, const Vec2& direction, const Vec2& a,
                                      const Vec2& b);

}  // namespace ebug::basestation::tracking

#endif
