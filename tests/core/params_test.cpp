#include "ebug/core/params.h"

#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_EQ(params_validate(p), Status::kOk);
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
    const float wanted = info.min_value + (info.max_value - info.min_value) * 0.25f;
    ASSERT_EQ(param_set(&p, id, wanted), Status::kOk) << info.name;
    float got = -1.0f;
    ASSERT_EQ(param_get(p, id, &got), Status::kOk);
    EXPECT_NEAR(got, wanted, 0.5f) << info.name;  // millisecond values round to whole ms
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

TEST(Params, MillisecondParametersRoundToWholeMilliseconds) {
  Params p = default_params();
  ASSERT_EQ(param_set(&p, ParamId::kTTrapMs, 1234.6f), Status::kOk);
  EXPECT_EQ(p.t_trap_ms, 1235u);
}

}  // namespace
}  // namespace ebug::core
