#include "depvrPotsPhantom.h"
#include "gtest/gtest.h"
#include <algorithm>
#include <cmath>

using namespace depvr;

namespace
{
float
At(const VolumeType * v, double x, double y, double z)
{
  VolumeType::PointType p;
  p[0] = x, p[1] = y, p[2] = z;
  VolumeType::IndexType idx;
  v->TransformPhysicalPointToIndex(p, idx);
  return v->GetPixel(idx);
}

class PotsPhantomFixture : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    s_Phantom = PotsPhantom::New();
    s_Phantom->SetSize(48);
    s_Phantom->Generate();
  }
  static void
  TearDownTestSuite()
  {
    s_Phantom = nullptr;
  }
  static PotsPhantom::Pointer s_Phantom;
};
PotsPhantom::Pointer PotsPhantomFixture::s_Phantom;
} // namespace

TEST_F(PotsPhantomFixture, GeometryIsTwoOpenPotsInATubeGrid)
{
  const VolumeType * r = s_Phantom->GetReference();
  EXPECT_EQ(r->GetLargestPossibleRegion().GetSize()[0], 48u);
  EXPECT_NEAR(r->GetSpacing()[0], 128.0 / 48, 1e-12);
  // Pot wall at radius 16 mm from the axis at x = -28, mid height.
  EXPECT_NEAR(At(r, -28 + 16, 0, 0), PotsPhantom::kPotValue, 0.35);
  // Inside the pot (air) and open at the top: no lid.
  EXPECT_LT(At(r, -28, 0, 10), 0.05f);
  EXPECT_LT(At(r, -28, 0, 25.5), 0.05f);
  // The bottom is closed.
  EXPECT_GT(At(r, -28, 0, -24), 0.6f);
  // A tube of the grid in front of the pots.
  EXPECT_NEAR(At(r, 0, -36, 0), PotsPhantom::kTubeValue, 0.05);
  // Air between them.
  EXPECT_LT(At(r, 0, -20, 12), 0.05f);
}

TEST_F(PotsPhantomFixture, HeatSourcesAreHotAndTheBoxFacesCold)
{
  const VolumeType * t = s_Phantom->GetDependent();
  EXPECT_FLOAT_EQ(At(t, -28, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(At(t, 28, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(At(t, -63, 0, 0), 0.0f);
  EXPECT_FLOAT_EQ(At(t, 0, 0, 63), 0.0f);
  const auto n = t->GetBufferedRegion().GetNumberOfPixels();
  const float * d = t->GetBufferPointer();
  // Maximum principle: a steady state without sources lies between its boundary values.
  EXPECT_GE(*std::min_element(d, d + n), 0.0f);
  EXPECT_LE(*std::max_element(d, d + n), 1.0f + 1e-6f);
  EXPECT_LE(s_Phantom->GetFinalResidual(), s_Phantom->GetTolerance());
}

// Independent check of the solved equation: at free cells, T equals the conductivity-weighted
// (harmonic face means) average of its six neighbours.
TEST_F(PotsPhantomFixture, TemperatureSatisfiesTheDiscreteHeatEquation)
{
  const VolumeType * t = s_Phantom->GetDependent();
  const VolumeType * r = s_Phantom->GetReference();
  const long n = 48;
  auto k = [&](long x, long y, long z) {
    VolumeType::IndexType i{ { x, y, z } };
    return std::max<double>(r->GetPixel(i), PotsPhantom::kMinimumConductivity);
  };
  auto T = [&](long x, long y, long z) {
    VolumeType::IndexType i{ { x, y, z } };
    return static_cast<double>(t->GetPixel(i));
  };
  double worst = 0;
  for (long z = 2; z < n - 2; z += 3)
    for (long y = 2; y < n - 2; y += 3)
      for (long x = 2; x < n - 2; x += 3)
      {
        VolumeType::PointType p;
        VolumeType::IndexType i{ { x, y, z } };
        t->TransformIndexToPhysicalPoint(i, p);
        if (PotsPhantom::InSource(p[0], p[1], p[2]))
          continue;
        const long nb[6][3] = { { x - 1, y, z }, { x + 1, y, z }, { x, y - 1, z },
                                { x, y + 1, z }, { x, y, z - 1 }, { x, y, z + 1 } };
        double num = 0, den = 0;
        for (const auto & q : nb)
        {
          const double a = k(x, y, z), b = k(q[0], q[1], q[2]);
          const double f = 2 * a * b / (a + b);
          num += f * T(q[0], q[1], q[2]);
          den += f;
        }
        worst = std::max(worst, std::abs(num / den - T(x, y, z)));
      }
  EXPECT_LT(worst, 2e-3);
}

TEST_F(PotsPhantomFixture, PotsAreWarmerInTheMiddleThanAtTopAndBottom)
{
  const VolumeType * t = s_Phantom->GetDependent();
  const float middle = At(t, -28 + 16, 0, 0);
  EXPECT_GT(middle, At(t, -28 + 16, 0, 22));
  EXPECT_GT(middle, At(t, -28 + 16, 0, -22));
}

TEST(PotsPhantom, RefusesTinySizes)
{
  auto p = PotsPhantom::New();
  p->SetSize(4);
  EXPECT_THROW(p->Generate(), itk::ExceptionObject);
}
