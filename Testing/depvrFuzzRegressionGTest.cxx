// Regression cases of crashes found by the fuzzers (Testing/fuzz); the crashing inputs are also
// kept in the seed corpora so that every fuzzing run replays them.
#include "depvrClassificationTable.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrSigmoidTransferFunction.h"
#include "gtest/gtest.h"
#include <cmath>

using namespace depvr;

// depvrFuzzTransferFunction, regression-nan-evaluate: points near +-1e308 made the table's
// sample values NaN (the range overflows to inf, times 0), and Evaluate(NaN) read past the end
// of the point list (std::upper_bound returned end()). NaN now reads the first point.
TEST(FuzzRegression, EvaluatingNaNOrAnOverflowingRangeStaysInsideThePoints)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { -1e308, 0.0 }, { 1e308, 0.5 } });
  f->SetColorPoints({ { -1e308, { { 0, 0, 0 } } }, { 0.0, { { 0.5, 0.5, 0.5 } } }, { 1e308, { { 1, 1, 1 } } } });
  EXPECT_EQ(f->EvaluateOpacity(std::nan("")), 0.0);
  EXPECT_EQ(f->EvaluateColor(std::nan(""))[0], 0.0);
  ClassificationTable table;
  table.Build(*f, PhongParameters{}, 0.5, 64);
  unsigned int index;
  float fraction;
  const float a = table.AlphaStepAt(table.Position(1.0f), index, fraction);
  EXPECT_TRUE(a >= 0.0f && a <= 1.0f) << a; // was NaN: the table's values overflowed
}

// depvrFuzzTransferFunction, regression-nan-slope: a sigmoid with a NaN slope gave NaN opacities,
// which std::clamp let into the table. NaN opacity is now empty.
TEST(FuzzRegression, NaNOpacityTabulatesAsEmpty)
{
  auto s = SigmoidTransferFunction::New();
  s->SetOffset(0.3);
  s->SetSlope(std::nan(""));
  s->SetColorPoints({ { 0.0, { { 0, 0, 0 } } }, { 1.0, { { 1, 1, 1 } } } });
  ClassificationTable table;
  table.Build(*s, PhongParameters{}, 0.5, 64);
  unsigned int index;
  float fraction;
  EXPECT_EQ(table.AlphaStepAt(table.Position(0.5f), index, fraction), 0.0f);
}
