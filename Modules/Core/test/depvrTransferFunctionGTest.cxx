#include "depvrClassificationTable.h"
#include "depvrMaterialTransferFunction.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrSigmoidTransferFunction.h"
#include "gtest/gtest.h"
#include <cmath>
#include <cstring>
#include <random>

using namespace depvr;

TEST(PiecewiseLinearTransferFunction, InterpolatesBetweenPointsAndClampsOutside)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { 10.0, 0.0 }, { 20.0, 0.5 }, { 30.0, 0.1 } });
  EXPECT_DOUBLE_EQ(f->EvaluateOpacity(15.0), 0.25);
  EXPECT_DOUBLE_EQ(f->EvaluateOpacity(25.0), 0.3);
  EXPECT_DOUBLE_EQ(f->EvaluateOpacity(-100.0), 0.0);
  EXPECT_DOUBLE_EQ(f->EvaluateOpacity(1000.0), 0.1);
  double lo, hi;
  f->GetValueRange(lo, hi);
  EXPECT_EQ(lo, 10.0);
  EXPECT_EQ(hi, 30.0);
}

TEST(PiecewiseLinearTransferFunction, SortsPointsGivenOutOfOrder)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { 1.0, 1.0 }, { 0.0, 0.0 } });
  EXPECT_DOUBLE_EQ(f->EvaluateOpacity(0.25), 0.25);
}

TEST(PiecewiseLinearTransferFunction, PhongColoursScaleTheColour)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetColorPoints({ { 0.0, { { 1.0, 0.5, 0.0 } } } });
  PhongParameters phong;
  phong.Ambient = 0.1;
  phong.Diffuse = 0.6;
  phong.Specular = 0.4;
  phong.Exponent = 7.0;
  const Classification c = f->Evaluate(3.0, phong);
  EXPECT_DOUBLE_EQ(c.Ambient[1], 0.05);
  EXPECT_DOUBLE_EQ(c.Diffuse[0], 0.6);
  EXPECT_DOUBLE_EQ(c.Specular[2], 0.4);
  EXPECT_DOUBLE_EQ(c.Exponent, 7.0);
}

TEST(ParseOpacityPoints, ReadsValueOpacityPairs)
{
  const auto p = ParseOpacityPoints("0:0,100.5:0.25,1e3:1");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[1].Value, 100.5);
  EXPECT_DOUBLE_EQ(p[1].Opacity, 0.25);
  EXPECT_DOUBLE_EQ(p[2].Value, 1000.0);
}

TEST(ParseOpacityPoints, RefusesMalformedItems)
{
  for (const char * bad : { "", "1", "1:2:3", "a:0.5", "0:1.5", "0:-0.1", "0:nan", "0:0,", "0:0.5x" })
  {
    EXPECT_THROW(ParseOpacityPoints(bad), std::invalid_argument) << bad;
  }
}

TEST(ParseColorPoints, ReadsFourFieldsAndRefusesOutOfRange)
{
  const auto p = ParseColorPoints("0:0:0.5:1,10:1:1:1");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[0].Color[1], 0.5);
  EXPECT_THROW(ParseColorPoints("0:0:0:2"), std::invalid_argument);
  EXPECT_THROW(ParseColorPoints("0:0:0"), std::invalid_argument);
}

TEST(SigmoidTransferFunction, MatchesTheThesisFormula)
{
  auto f = SigmoidTransferFunction::New();
  f->SetMaximumOpacity(0.8);
  f->SetSlope(3.0);
  f->SetOffset(2.0);
  for (double x : { -1.0, 1.5, 2.0, 2.3, 5.0 })
  {
    EXPECT_NEAR(f->EvaluateOpacity(x), 0.8 * (1.0 + std::tanh(3.0 * (x - 2.0))) / 2.0, 1e-15);
  }
  EXPECT_DOUBLE_EQ(f->EvaluateOpacity(2.0), 0.4);
}

TEST(SigmoidTransferFunction, TableCoversTheTransition)
{
  auto f = SigmoidTransferFunction::New();
  f->SetSlope(0.5);
  f->SetOffset(100.0);
  double lo, hi;
  f->GetValueRange(lo, hi);
  EXPECT_LE(f->EvaluateOpacity(lo), 1e-6);
  EXPECT_GE(f->EvaluateOpacity(hi), 1.0 - 1e-6);
}

TEST(MaterialTransferFunction, WeightIsTheThesisTriangle)
{
  auto f = MaterialTransferFunction::New();
  MaterialTransferFunction::Material m;
  m.Center = 100.0;
  m.Width = 50.0;
  m.Opacity = 0.5;
  f->AddMaterial(m);
  EXPECT_DOUBLE_EQ(f->EvaluateWeights(100.0)[0], 1.0);
  EXPECT_DOUBLE_EQ(f->EvaluateWeights(125.0)[0], 0.5);
  EXPECT_DOUBLE_EQ(f->EvaluateWeights(75.0)[0], 0.5);
  EXPECT_DOUBLE_EQ(f->EvaluateWeights(151.0)[0], 0.0);
  EXPECT_DOUBLE_EQ(f->Evaluate(125.0, PhongParameters()).Opacity, 0.25);
}

TEST(MaterialTransferFunction, OverlappingWeightsAreNormalisedToOne)
{
  auto f = MaterialTransferFunction::New();
  MaterialTransferFunction::Material a, b;
  a.Center = 0.0;
  a.Width = 100.0;
  a.Opacity = 1.0;
  a.Diffuse = { { 1.0, 0.0, 0.0 } };
  b.Center = 20.0;
  b.Width = 100.0;
  b.Opacity = 1.0;
  b.Diffuse = { { 0.0, 0.0, 1.0 } };
  f->AddMaterial(a);
  f->AddMaterial(b);
  // At 10: raw weights 0.9 and 0.9 sum to 1.8 -> 0.5 each.
  const auto w = f->EvaluateWeights(10.0);
  EXPECT_DOUBLE_EQ(w[0], 0.5);
  EXPECT_DOUBLE_EQ(w[1], 0.5);
  const Classification c = f->Evaluate(10.0, PhongParameters());
  EXPECT_DOUBLE_EQ(c.Opacity, 1.0);
  EXPECT_DOUBLE_EQ(c.Diffuse[0], 0.5);
  EXPECT_DOUBLE_EQ(c.Diffuse[2], 0.5);
  // Where they sum below one nothing is scaled: at 95, 0.05 + 0.25.
  const auto v = f->EvaluateWeights(95.0);
  EXPECT_NEAR(v[0], 0.05, 1e-12);
  EXPECT_NEAR(v[1], 0.25, 1e-12);
}

TEST(MaterialTransferFunction, RefusesNonPositiveWidth)
{
  auto f = MaterialTransferFunction::New();
  MaterialTransferFunction::Material m;
  m.Width = 0.0;
  EXPECT_THROW(f->AddMaterial(m), itk::ExceptionObject);
}

TEST(ClassificationTable, StepOpacityIsCorrectedForTheStepLength)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { 0.0, 0.3 }, { 1.0, 0.3 } });
  ClassificationTable t;
  t.Build(*f, PhongParameters(), 0.25);
  unsigned int i;
  float fr;
  EXPECT_NEAR(t.AlphaStepAt(t.Position(0.5f), i, fr), 1.0 - std::pow(0.7, 0.25), 1e-7);
  EXPECT_NEAR(ClassificationTable::CorrectOpacity(0.3, 2.0), 1.0 - 0.49, 1e-15);
  EXPECT_EQ(ClassificationTable::CorrectOpacity(1.0, 0.1), 1.0);
  EXPECT_EQ(ClassificationTable::CorrectOpacity(1.0, 0.0), 0.0);
}

// At a transfer function's points the table reads the function, not a blend across the kink:
// points at simple fractions of the table's range get an entry each.
TEST(ClassificationTable, ValuesAtTheFunctionsPointsReadTheFunctionExactly)
{
  struct Case
  {
    std::vector<PiecewiseLinearTransferFunction::OpacityPoint> Opacity;
    std::vector<PiecewiseLinearTransferFunction::ColorPoint> Color;
    std::vector<std::pair<double, double>> Expected; // value, opacity per mm
    double Tolerance;
  };
  const std::vector<Case> cases = {
    // Opacity 1 from v = 1, colours up to 2 (the render command's default colours on a volume of 1).
    { { { 0.0, 0.0 }, { 1.0, 1.0 } }, { { 1.0, { { 0.3, 0.3, 0.3 } } }, { 2.0, { { 1, 1, 1 } } } },
      { { 1.0, 1.0 }, { 2.0, 1.0 }, { 0.5, 0.5 } }, 0.0 },
    { { { 0.0, 0.0 }, { 1.0, 1.0 }, { 3.0, 1.0 } }, {}, { { 1.0, 1.0 }, { 3.0, 1.0 } }, 0.0 },
    { { { 0.0, 0.0 }, { 0.5, 1.0 }, { 1.0, 0.0 } }, {}, { { 0.5, 1.0 } }, 0.0 },
    // A point at no simple fraction does not undo the others.
    { { { 0.0, 0.0 }, { 0.123456, 0.1 }, { 0.5, 1.0 }, { 1.0, 1.0 } }, {}, { { 0.5, 1.0 } }, 0.0 },
    // A CT-like range whose spacing is not a power of two: within float rounding of the position.
    { { { -1000.0, 0.0 }, { 0.0, 0.2 }, { 500.0, 0.8 }, { 3000.0, 0.8 } }, {}, { { 0.0, 0.2 }, { 500.0, 0.8 } }, 1e-6 },
  };
  for (const Case & k : cases)
  {
    auto f = PiecewiseLinearTransferFunction::New();
    f->SetOpacityPoints(k.Opacity);
    if (!k.Color.empty())
      f->SetColorPoints(k.Color);
    ClassificationTable t;
    t.Build(*f, PhongParameters(), 0.25);
    for (const auto & e : k.Expected)
    {
      unsigned int i;
      float fr;
      t.AlphaStepAt(t.Position(static_cast<float>(e.first)), i, fr);
      ClassificationTable::Entry entry;
      t.EntryAt(i, fr, entry);
      EXPECT_NEAR(entry.AlphaPerMm, e.second, k.Tolerance) << "at " << e.first;
      EXPECT_NEAR(t.AlphaStepAt(t.Position(static_cast<float>(e.first)), i, fr),
                  ClassificationTable::CorrectOpacity(e.second, 0.25), k.Tolerance + 1e-7)
        << "at " << e.first;
    }
  }
}

TEST(ClassificationTable, NaNAndInfinitiesReadTheEnds)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { 0.0, 0.0 }, { 1.0, 1.0 } });
  ClassificationTable t;
  t.Build(*f, PhongParameters(), 1.0);
  unsigned int i;
  float fr;
  EXPECT_EQ(t.AlphaStepAt(t.Position(std::nanf("")), i, fr), 0.0f);
  EXPECT_EQ(t.AlphaStepAt(t.Position(-INFINITY), i, fr), 0.0f);
  EXPECT_EQ(t.AlphaStepAt(t.Position(INFINITY), i, fr), 1.0f);
}

// The renderer's four-wide lookups (PositionsOf) against Position and IndexAt value by value:
// the same index and fraction bit for bit, and "finite" exactly where std::isfinite says so,
// for random values in and around the range, the ends, entry boundaries, NaN and infinities.
TEST(ClassificationTable, FourPositionsAtOnceEqualThePositionsOneByOne)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { -3.0, 0.0 }, { 0.7, 0.4 }, { 11.0, 1.0 } });
  ClassificationTable t;
  t.Build(*f, PhongParameters(), 0.5);
  ASSERT_TRUE(t.HasFloatPositions());
  const float lo = static_cast<float>(t.GetLower()), hi = static_cast<float>(t.GetUpper());
  const float span = hi - lo;
  std::vector<float> values = { lo, hi, std::nextafter(hi, 1e30f), std::nextafter(lo, -1e30f), 0.0f, -0.0f,
                                std::nanf(""), INFINITY, -INFINITY, 1e30f, -1e30f };
  for (unsigned int e = 0; e < t.GetNumberOfEntries(); e += 7)
  {
    values.push_back(lo + span * e / static_cast<float>(t.GetNumberOfEntries() - 1)); // on entries
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(lo - 0.2f * span, hi + 0.2f * span);
  for (int k = 0; k < 4000; ++k)
  {
    values.push_back(u(rng));
  }
  while (values.size() % 4 != 0)
  {
    values.push_back(hi);
  }
  for (std::size_t k = 0; k < values.size(); k += 4)
  {
    int32_t index[4];
    float fraction[4];
    unsigned int finite = 0;
    t.PositionsOf(&values[k], index, fraction, finite);
    for (int l = 0; l < 4; ++l)
    {
      const float v = values[k + l];
      unsigned int i;
      float fr;
      t.IndexAt(t.Position(v), i, fr);
      EXPECT_EQ(static_cast<unsigned int>(index[l]), i) << v;
      EXPECT_EQ(std::memcmp(&fraction[l], &fr, sizeof fr), 0) << v;
      EXPECT_EQ(((finite >> l) & 1u) != 0, std::isfinite(v)) << v;
    }
  }
}

TEST(ClassificationTable, TransparentFunctionIsReportedAsSuch)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { 0.0, 0.0 }, { 1.0, 0.0 } });
  ClassificationTable t;
  t.Build(*f, PhongParameters(), 1.0);
  EXPECT_FALSE(t.IsAnywhereOpaque());
}
