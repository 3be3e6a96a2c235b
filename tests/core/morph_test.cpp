#include <gtest/gtest.h>

#include "ebug/core/morph.h"

namespace ebug::core {
namespace {

constexpr uint16_t kAll = 0xFFFF;

TEST(MorphChoice, LowestTotalWinsOnlyBeyondTheHysteresis) {
  const float k_morph = default_params().k_morph;  // 1.5
  float totals[3] = {300.0f, 250.0f, 400.0f};
  EXPECT_EQ(morph_choose_shape(totals, kAll, 3, 0, k_morph), 0);  // 300 < 1.5 * 250: stay
  totals[1] = 190.0f;
  EXPECT_EQ(morph_choose_shape(totals, kAll, 3, 0, k_morph), 1);  // 300 > 285: switch
  totals[1] = 200.0f;
  EXPECT_EQ(morph_choose_shape(totals, kAll, 3, 0, k_morph), 0);  // exactly 1.5 times: not greater
  EXPECT_EQ(morph_choose_shape(totals, kAll, 3, 1, k_morph), 1);  // the current shape is already lowest
}

TEST(MorphChoice, NoFlipFlopBetweenShapesOfNearEqualError) {
  const float k_morph = default_params().k_morph;
  uint8_t current = 0;
  int switches = 0;
  // Two shapes whose totals alternate around each other by +-10 % for many rounds.
  for (int round = 0; round < 50; ++round) {
    const float wobble = (round % 2 == 0) ? 1.1f : 0.9f;
    const float totals[2] = {200.0f * wobble, 200.0f / wobble};
    const uint8_t next = morph_choose_shape(totals, kAll, 2, current, k_morph);
    switches += next != current ? 1 : 0;
    current = next;
  }
  EXPECT_EQ(switches, 0);
}

TEST(MorphChoice, IneligibleShapesNeverWinAndAnIneligibleCurrentYields) {
  const float k_morph = default_params().k_morph;
  const float totals[3] = {500.0f, 10.0f, 400.0f};
  EXPECT_EQ(morph_choose_shape(totals, 0b101, 3, 0, k_morph), 0);  // shape 1 not eligible
  EXPECT_EQ(morph_choose_shape(totals, 0b100, 3, 0, k_morph), 2);  // current broken: any eligible shape
  EXPECT_EQ(morph_choose_shape(totals, 0, 3, 0, k_morph), 0);      // nothing eligible: stay
}

TEST(MorphTimer, BlocksASecondSwitchWithinTMorph) {
  const Params p = default_params();  // T_morph 500 ms
  MorphState state;
  morph_init(&state);
  EXPECT_TRUE(morph_timer_allows(state, 0, p));
  morph_record_switch(&state, 10000);
  EXPECT_FALSE(morph_timer_allows(state, 10499, p));
  EXPECT_TRUE(morph_timer_allows(state, 10500, p));
}

TEST(MorphRound, SendsOneShapePerStepThenDecides) {
  MorphState state;
  morph_init(&state);
  EXPECT_FALSE(morph_round_advance(&state, 3).send_error);  // no round open
  ASSERT_TRUE(morph_open_round(&state, 1));
  EXPECT_FALSE(morph_open_round(&state, 1));  // the same round again (a second trigger): ignored
  for (uint8_t s = 0; s < 3; ++s) {
    const MorphRoundStep step = morph_round_advance(&state, 3);
    EXPECT_TRUE(step.send_error);
    EXPECT_EQ(step.shape_index, s);
    EXPECT_FALSE(step.decide);
  }
  const MorphRoundStep last = morph_round_advance(&state, 3);
  EXPECT_FALSE(last.send_error);
  EXPECT_TRUE(last.decide);
  EXPECT_FALSE(state.evaluating);
}

TEST(MorphRound, TotalsOnlyCompleteValidReportsOfTheCurrentRound) {
  MorphState state;
  morph_init(&state);
  ASSERT_TRUE(morph_open_round(&state, 4));
  ShapeTable shapes{};
  shapes.count = 3;
  shapes.shapes[0] = shape_line3();
  shapes.shapes[1] = shape_equilateral_triangle();
  shapes.shapes[2] = shape_builtin(ShapeKind::kLine, 2);  // too small for three robots
  auto error = [](uint8_t sender, uint8_t shape, uint16_t round, float value) {
    return PeerMessage{PeerKind::kMorphError, sender, kNoRobot, shape, 1, round, value};
  };
  morph_receive_error(&state, error(2, 0, 4, 100.0f));
  morph_receive_error(&state, error(3, 0, 4, 50.0f));
  morph_receive_error(&state, error(2, 1, 4, 30.0f));
  morph_receive_error(&state, error(3, 1, 4, -1.0f));  // robot 3 cannot see its LLs in shape 1
  morph_receive_error(&state, error(2, 2, 4, 1.0f));
  morph_receive_error(&state, error(3, 2, 4, 1.0f));
  morph_receive_error(&state, error(3, 0, 3, 999.0f));  // stale round
  EXPECT_FLOAT_EQ(state.total_mm[0], 150.0f);
  EXPECT_EQ(morph_eligible_mask(state, shapes, 2), 0b001);
  EXPECT_EQ(morph_eligible_mask(state, shapes, 3), 0);  // a follower did not report
  // A round only moves forwards, and opening one keeps the timer.
  morph_record_switch(&state, 777);
  EXPECT_FALSE(morph_open_round(&state, 3));
  ASSERT_TRUE(morph_open_round(&state, 5));
  EXPECT_FLOAT_EQ(state.total_mm[0], 0.0f);
  EXPECT_TRUE(state.has_morphed);
  EXPECT_EQ(state.last_morph_ms, 777u);
}

}  // namespace
}  // namespace ebug::core
