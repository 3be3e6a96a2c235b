#include "ebug/core/params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <string>
#include <utility>

#include "ebug/core/angle.h"

namespace ebug::core {
namespace {

TEST(Params, DefaultsAreTableOne) {
  const Params p = default_params();
  EXPECT_FLOAT_EQ(p.l_constraint0_mm, 360.0f);
  EXPECT_FLOAT_EQ(p.v_leader_mm_s, 30.0f);
  EXPECT_FLOAT_EQ(p.k_omega_per_s, 1.5f);
  EXPECT_FLOAT_EQ(p.r_dzone_mm, 100.0f);
  EXPECT_FLOAT_EQ(p.r_avoid_mm, 100.0f);
  EXPECT_FLOAT_EQ(p.r_wf_mm, 20.0f);
  EXPECT_FLOAT_EQ(p.r_stop_mm, 5.0f);
  EXPECT_FLOAT_EQ(p.k_rise, 10.0f);
  EXPECT_FLOAT_EQ(p.omega_min_rad_s, 1.0f);
  EXPECT_FLOAT_EQ(p.omega_max_rad_s, 2.5f);
  EXPECT_FLOAT_EQ(p.k_scale, 0.999f);
  EXPECT_FLOAT_EQ(p.k_scale_min, 0.5f);
  EXPECT_EQ(p.t_morph_ms, 500u);
  EXPECT_FLOAT_EQ(p.k_morph, 1.5f);
  EXPECT_FLOAT_EQ(p.theta_side_rad, deg_to_rad(60.0f));
  EXPECT_FLOAT_EQ(p.v_lock_mm_s, 70.0f);
  EXPECT_EQ(p.t_trap_ms, 1500u);
  EXPECT_EQ(p.t_escape_ms, 10000u);
  // The values Table I leaves open (docs/algorithm.md).
  EXPECT_FLOAT_EQ(p.r_scan_mm, 600.0f);
  EXPECT_FLOAT_EQ(p.v_trap_mm_s, 5.0f);
  EXPECT_FLOAT_EQ(p.escape_step_rad, deg_to_rad(1.0f));
  EXPECT_FLOAT_EQ(p.body_diameter_mm, 120.0f);
  EXPECT_FLOAT_EQ(p.v_max_mm_s, 300.0f);
  EXPECT_FLOAT_EQ(p.omega_max_out_rad_s, 6.0f);
  EXPECT_EQ(p.t_lost_ms, 1000u);
  EXPECT_EQ(params_validate(p), Status::kOk);
}

// The id of a parameter is its PARAM key and its slot in PARAM_BLOCK and the EEPROM: reordering
// or inserting a row of EBUG_CORE_PARAMS would make stored settings and peers read the wrong values.
TEST(Params, KeysKeepTheirPublishedOrder) {
  const char* const published[] = {"l_constraint0_mm",
                                   "v_leader_mm_s",
                                   "k_omega_per_s",
                                   "r_dzone_mm",
                                   "r_avoid_mm",
                                   "r_wf_mm",
                                   "r_stop_mm",
                                   "r_scan_mm",
                                   "k_rise",
                                   "omega_min_rad_s",
                                   "omega_max_rad_s",
                                   "k_scale",
                                   "k_scale_min",
                                   "k_morph",
                                   "t_morph_ms",
                                   "theta_side_rad",
                                   "v_lock_mm_s",
                                   "v_trap_mm_s",
                                   "t_trap_ms",
                                   "t_escape_ms",
                                   "escape_step_rad",
                                   "body_diameter_mm",
                                   "v_max_mm_s",
                                   "omega_max_out_rad_s",
                                   "t_lost_ms",
                                   "avc_when_clear",
                                   "escape_at_v_lock",
                                   "wf_hold_direction",
                                   "scale_ahead_only",
                                   "morph_back_to_start",
                                   "leader_speed_feed_forward",
                                   "vc_sign_hold",
                                   "trap_from_motion",
                                   "morph_when_blocked",
                                   "wf_walls_only",
                                   "avoid_ignore_robots_behind",
                                   "morph_settle",
                                   "trap_needs_no_progress",
                                   "morph_no_return_to_blocked",
                                   "wf_closing_cap",
                                   "common_ll_heading",
                                   "vc_catch_up",
                                   "morph_reassigns_fps",
                                   "morph_when_fp_walled"};
  ASSERT_EQ(std::size(published), static_cast<size_t>(ParamId::kCount));
  for (uint8_t i = 0; i < static_cast<uint8_t>(ParamId::kCount); ++i) {
    EXPECT_STREQ(param_info(static_cast<ParamId>(i)).name, published[i]) << "key " << int{i};
  }
}

TEST(Params, EveryParameterHasAUnitMatchingItsName) {
  for (uint8_t i = 0; i < static_cast<uint8_t>(ParamId::kCount); ++i) {
    const auto id = static_cast<ParamId>(i);
    const char* unit = param_unit(id);
    ASSERT_NE(unit, nullptr) << int{i};
    const std::string name = param_info(id).name;
    const auto ends_with = [&](const std::string& tail) {
      return name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    // Names carry their unit as a suffix (the plain factors K_* have none).
    const std::string expected = ends_with("_mm_s")    ? "mm/s"
                                 : ends_with("_mm")    ? "mm"
                                 : ends_with("_rad_s") ? "rad/s"
                                 : ends_with("_per_s") ? "1/s"
                                 : ends_with("_rad")   ? "rad"
                                 : ends_with("_ms")    ? "ms"
                                                       : "";
    EXPECT_EQ(unit, expected) << name;
  }
  EXPECT_EQ(param_unit(ParamId::kCount), nullptr);
}

TEST(Params, SetAndGetEveryParameterByIdAndName) {
  Params p = default_params();
  for (uint8_t i = 0; i < static_cast<uint8_t>(ParamId::kCount); ++i) {
    const auto id = static_cast<ParamId>(i);
    const ParamInfo info = param_info(id);
    ASSERT_NE(info.name, nullptr);
    ParamId found{};
    ASSERT_EQ(param_find(info.name, &found), Status::kOk) << info.name;
    EXPECT_EQ(found, id);
    // An option (a B row) takes 0 or 1 only; the others a quarter into their range.
    const float wanted = info.option ? 1.0f : info.min_value + (info.max_value - info.min_value) * 0.25f;
    ASSERT_EQ(param_set(&p, id, wanted), Status::kOk) << info.name;
    float got = -1.0f;
    ASSERT_EQ(param_get(p, id, &got), Status::kOk);
    EXPECT_NEAR(got, wanted, 0.5f) << info.name;  // millisecond values round to whole ms
  }
}

TEST(Params, MillisecondValuesRoundHalfUp) {
  Params p = default_params();
  const std::pair<float, uint32_t> cases[] = {{0.0f, 0u}, {0.49999997f, 0u}, {0.5f, 1u},
                                              {1.5f, 2u}, {2.4f, 2u},        {600000.0f, 600000u}};
  for (const auto& [value, ms] : cases) {
    ASSERT_EQ(param_set(&p, ParamId::kTLostMs, value), Status::kOk) << value;
    EXPECT_EQ(p.t_lost_ms, ms) << value;
  }
}

TEST(Params, RejectsOutOfRangeAndNanWithoutChangingAnything) {
  Params p = default_params();
  EXPECT_EQ(param_set(&p, ParamId::kRAvoidMm, -1.0f), Status::kInvalidArgument);
  EXPECT_EQ(param_set(&p, ParamId::kKScale, NAN), Status::kInvalidArgument);
  EXPECT_FLOAT_EQ(p.r_avoid_mm, 100.0f);
  EXPECT_FLOAT_EQ(p.k_scale, 0.999f);
  EXPECT_EQ(param_set(&p, ParamId::kCount, 1.0f), Status::kNotFound);
  ParamId id{};
  EXPECT_EQ(param_find("no_such_param", &id), Status::kNotFound);
  EXPECT_EQ(param_info(ParamId::kCount).name, nullptr);
}

TEST(Params, ValidateRejectsZonesOutOfOrder) {
  Params p = default_params();
  p.r_wf_mm = p.r_avoid_mm + 1.0f;  // R_wf must lie inside R_avoid
  EXPECT_EQ(params_validate(p), Status::kInvalidArgument);
  p = default_params();
  p.omega_min_rad_s = 3.0f;  // above omega_max
  EXPECT_EQ(params_validate(p), Status::kInvalidArgument);
}

// The relations at equality: R_stop < R_wf < R_avoid are strict, R_avoid <= R_scan and
// omega_min <= omega_max are not (params.h).
TEST(Params, ValidateDecidesEqualZonesAsDocumented) {
  Params p = default_params();
  p.r_avoid_mm = p.r_scan_mm;  // avoid everything it can sense
  EXPECT_EQ(params_validate(p), Status::kOk);
  p = default_params();
  p.omega_min_rad_s = p.omega_max_rad_s;  // a constant avoidance gain
  EXPECT_EQ(params_validate(p), Status::kOk);
  p = default_params();
  p.r_wf_mm = p.r_avoid_mm;
  EXPECT_EQ(params_validate(p), Status::kInvalidArgument);
  p = default_params();
  p.r_stop_mm = p.r_wf_mm;
  EXPECT_EQ(params_validate(p), Status::kInvalidArgument);
}

TEST(Params, MillisecondParametersRoundToWholeMilliseconds) {
  Params p = default_params();
  ASSERT_EQ(param_set(&p, ParamId::kTTrapMs, 1234.6f), Status::kOk);
  EXPECT_EQ(p.t_trap_ms, 1235u);
}

}  // namespace
}  // namespace ebug::core
