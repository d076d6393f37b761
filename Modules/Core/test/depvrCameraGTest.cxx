#include "depvrCamera.h"
#include "gtest/gtest.h"
#include <cmath>

using namespace depvr;

namespace
{
void
ExpectVector(const Vector3d & v, double x, double y, double z)
{
  EXPECT_NEAR(v[0], x, 1e-12);
  EXPECT_NEAR(v[1], y, 1e-12);
  EXPECT_NEAR(v[2], z, 1e-12);
}

std::vector<Vector3d>
Box(double x0, double x1, double y0, double y1, double z0, double z1)
{
  std::vector<Vector3d> p;
  for (double x : { x0, x1 })
    for (double y : { y0, y1 })
      for (double z : { z0, z1 })
        p.push_back({ { x, y, z } });
  return p;
}
} // namespace

// The table of DESIGN.md 2, written out by hand.
TEST(Camera, NamedViewsLookFromTheirSideWithTheStatedUp)
{
  auto c = Camera::New();
  Vector3d d, u, r;
  c->SetView(CameraEnums::View::Right);
  c->GetAxes(d, u, r);
  ExpectVector(d, 1, 0, 0);
  ExpectVector(u, 0, 0, 1);
  ExpectVector(r, 0, -1, 0); // anterior (-y) on the right of the picture
  c->SetView(CameraEnums::View::Left);
  c->GetAxes(d, u, r);
  ExpectVector(d, -1, 0, 0);
  ExpectVector(u, 0, 0, 1);
  ExpectVector(r, 0, 1, 0);
  c->SetView(CameraEnums::View::Anterior);
  c->GetAxes(d, u, r);
  ExpectVector(d, 0, 1, 0);
  ExpectVector(u, 0, 0, 1);
  ExpectVector(r, 1, 0, 0); // the subject's left (+x) on the right, as facing a person
  c->SetView(CameraEnums::View::Posterior);
  c->GetAxes(d, u, r);
  ExpectVector(d, 0, -1, 0);
  ExpectVector(r, -1, 0, 0);
  c->SetView(CameraEnums::View::Superior);
  c->GetAxes(d, u, r);
  ExpectVector(d, 0, 0, -1);
  ExpectVector(u, 0, -1, 0);
  ExpectVector(r, -1, 0, 0);
  c->SetView(CameraEnums::View::Inferior);
  c->GetAxes(d, u, r);
  ExpectVector(d, 0, 0, 1);
  ExpectVector(u, 0, -1, 0);
  ExpectVector(r, 1, 0, 0);
}

TEST(Camera, AzimuthNinetyFromAnteriorIsTheLeftView)
{
  auto a = Camera::New();
  a->SetView(CameraEnums::View::Anterior);
  a->SetAzimuth(90.0);
  auto b = Camera::New();
  b->SetView(CameraEnums::View::Left);
  Vector3d d1, u1, r1, d2, u2, r2;
  a->GetAxes(d1, u1, r1);
  b->GetAxes(d2, u2, r2);
  ExpectVector(d1, d2[0], d2[1], d2[2]);
  ExpectVector(u1, u2[0], u2[1], u2[2]);
}

TEST(Camera, PositiveElevationLooksDownOnTheSubject)
{
  auto c = Camera::New();
  c->SetView(CameraEnums::View::Anterior);
  c->SetElevation(30.0);
  Vector3d d, u, r;
  c->GetAxes(d, u, r);
  ExpectVector(d, 0, std::cos(M_PI / 6), -std::sin(M_PI / 6));
  ExpectVector(u, 0, std::sin(M_PI / 6), std::cos(M_PI / 6));
  ExpectVector(r, 1, 0, 0);
}

TEST(Camera, FrameFitsTheProjectionWithFivePercentMarginsAndSquarePixels)
{
  auto c = Camera::New();
  c->SetView(CameraEnums::View::Anterior);
  // Box 200 mm wide (x) and 100 mm tall (z), centred at (10, 0, -5).
  const CameraFrame f = c->ComputeFrame(Box(-90, 110, -20, 20, -55, 45), 400, 100);
  // Width needs 200/400 = 0.5 mm/px, height 100/100 = 1 mm/px: the larger wins, plus 2 x 5%.
  EXPECT_NEAR(f.PixelSpacing, 1.0 * 1.1, 1e-12);
  EXPECT_NEAR(f.Center[0], 10.0, 1e-12);
  EXPECT_NEAR(f.Center[2], -5.0, 1e-12);
  c->SetZoom(2.0);
  EXPECT_NEAR(c->ComputeFrame(Box(-90, 110, -20, 20, -55, 45), 400, 100).PixelSpacing, 0.55, 1e-12);
}

TEST(Camera, PixelCentresAreSymmetricAboutTheFrameCentre)
{
  auto c = Camera::New();
  const CameraFrame f = c->ComputeFrame(Box(-10, 10, -10, 10, -10, 10), 4, 4);
  const Vector3d topLeft = f.RayOrigin(0, 0);
  const Vector3d bottomRight = f.RayOrigin(3, 3);
  EXPECT_NEAR(topLeft[0] + bottomRight[0], 2 * f.Center[0], 1e-12);
  EXPECT_NEAR(topLeft[2] + bottomRight[2], 2 * f.Center[2], 1e-12);
  EXPECT_LT(topLeft[0], bottomRight[0]); // column 0 at the left (-x in the anterior view)
  EXPECT_GT(topLeft[2], bottomRight[2]); // row 0 at the top (superior)
}

TEST(Camera, PanMovesTheCentreAcrossTheViewOnly)
{
  auto c = Camera::New(); // anterior: looks along +y
  const auto box = Box(-10, 10, -10, 10, -10, 10);
  const CameraFrame before = c->ComputeFrame(box, 8, 8);
  c->SetPan({ { 3.0, 7.0, -2.0 } }); // the y part lies along the view direction: ignored
  const CameraFrame after = c->ComputeFrame(box, 8, 8);
  EXPECT_NEAR(after.Center[0] - before.Center[0], 3.0, 1e-12);
  EXPECT_NEAR(after.Center[1] - before.Center[1], 0.0, 1e-12);
  EXPECT_NEAR(after.Center[2] - before.Center[2], -2.0, 1e-12);
  EXPECT_EQ(after.PixelSpacing, before.PixelSpacing);
  // Turned 90 deg of azimuth the camera looks along x: the x part is ignored, y counts.
  c->SetAzimuth(90.0);
  const CameraFrame turned = c->ComputeFrame(box, 8, 8);
  EXPECT_NEAR(turned.Center[0], 0.0, 1e-12);
  EXPECT_NEAR(turned.Center[1], 7.0, 1e-12);
  EXPECT_NEAR(turned.Center[2], -2.0, 1e-12);
}

TEST(Camera, RefusesZeroSizeAndBadZoom)
{
  auto c = Camera::New();
  EXPECT_THROW(c->ComputeFrame(Box(0, 1, 0, 1, 0, 1), 0, 10), std::invalid_argument);
  c->SetZoom(0.0);
  EXPECT_THROW(c->ComputeFrame(Box(0, 1, 0, 1, 0, 1), 10, 10), std::invalid_argument);
}

TEST(Camera, ViewNamesRoundTrip)
{
  for (const char * n : { "right", "left", "anterior", "posterior", "superior", "inferior" })
  {
    EXPECT_EQ(ToString(ViewFromString(n)), n);
  }
  EXPECT_THROW(ViewFromString("front"), std::invalid_argument);
}
