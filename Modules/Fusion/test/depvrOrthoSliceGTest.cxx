// The 2D fused viewer's slices (issue 6): geometry, and colours from the same table as 3D.
#include "depvrHSVFusionImageFilter.h"
#include "depvrPerceptualFusionImageFilter.h"
#include "depvrOrthoSlice.h"
#include "depvrPerceptualColorMap.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkTranslationTransform.h"
#include "gtest/gtest.h"
#include <functional>

using namespace depvr;

namespace
{
VolumeType::Pointer
MakeVolume(const std::array<unsigned, 3> & n, double spacing, const std::array<double, 3> & origin,
           const std::function<float(const VolumeType::PointType &)> & f)
{
  auto v = VolumeType::New();
  VolumeType::RegionType region;
  region.SetSize({ { n[0], n[1], n[2] } });
  v->SetRegions(region);
  v->SetSpacing(spacing);
  v->SetOrigin(origin.data());
  v->Allocate();
  itk::ImageRegionIteratorWithIndex<VolumeType> it(v, region);
  for (; !it.IsAtEnd(); ++it)
  {
    VolumeType::PointType p;
    v->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    it.Set(f(p));
  }
  return v;
}

double
RefField(const std::array<double, 3> & p)
{
  return 0.5 + 0.01 * p[0] - 0.02 * p[1] + 0.015 * p[2];
}

double
DepField(const std::array<double, 3> & q)
{
  return 0.4 + 0.02 * q[0] + 0.01 * q[1] - 0.01 * q[2];
}

itk::RGBPixel<float>
At(const RGBImageType * image, long column, long row)
{
  RGBImageType::IndexType idx{ { column, row } };
  return image->GetPixel(idx);
}
} // namespace

// Linear fields are interpolated exactly, so the pixel at the cursor is the colour table applied
// to the fields' values at the cursor and at its image under the transform.
TEST(OrthoSlice, SliceColoursEqualTheFusionFormulaAtTheCursor)
{
  auto ref = MakeVolume({ 21, 21, 21 }, 1.0, { { -10, -10, -10 } }, [](const VolumeType::PointType & p) {
    return static_cast<float>(RefField({ { p[0], p[1], p[2] } }));
  });
  auto dep = MakeVolume({ 12, 12, 12 }, 2.0, { { -9, -11, -10 } }, [](const VolumeType::PointType & p) {
    return static_cast<float>(DepField({ { p[0], p[1], p[2] } }));
  });
  using Translation = itk::MatrixOffsetTransformBase<double, 3, 3>;
  auto transform = Translation::New();
  Translation::OutputVectorType offset;
  offset[0] = 1.5, offset[1] = -2.0, offset[2] = 0.5;
  transform->SetOffset(offset);
  const std::array<double, 3> cursor{ { 2.3, -1.7, 3.1 } };
  std::array<double, 3> q;
  for (int a = 0; a < 3; ++a)
    q[a] = cursor[a] + offset[a];
  const auto expected = HSVFusionColor(RefField(cursor), DepField(q), true, 0.8);
  for (SliceOrientation o : { SliceOrientation::Axial, SliceOrientation::Coronal, SliceOrientation::Sagittal })
  {
    for (bool radiological : { true, false })
    {
      const SliceGeometry g = MakeSliceGeometry(o, DomainBox(ref), cursor, 0.7, radiological);
      const auto p = g.Point(g.CursorColumn, g.CursorRow);
      for (int a = 0; a < 3; ++a)
        EXPECT_DOUBLE_EQ(p[a], cursor[a]);
      auto slice = FusedSlice(ref, dep, transform, g, 0.8);
      const auto c = At(slice, g.CursorColumn, g.CursorRow);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(c[k], expected[k], 1e-5) << ToString(o) << " " << radiological;
      // A pixel away from the cursor: the same formula at its own world point.
      const auto p2 = g.Point(g.CursorColumn + 3, g.CursorRow - 2);
      std::array<double, 3> q2;
      for (int a = 0; a < 3; ++a)
        q2[a] = p2[a] + offset[a];
      const auto e2 = HSVFusionColor(RefField(p2), DepField(q2), true, 0.8);
      const auto c2 = At(slice, g.CursorColumn + 3, g.CursorRow - 2);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(c2[k], e2[k], 1e-5);
    }
  }
}

// The 3D filter's V is the reference picture's luminance and its dependent grey the dependent
// picture's: grey pictures of the slice's values give the slice's colour, for both maps.
TEST(OrthoSlice, EqualInputsGiveEqualColoursIn2DAnd3D)
{
  for (const auto map : { FusionColorMapEnums::ColorMap::HSV, FusionColorMapEnums::ColorMap::Perceptual })
  {
    for (double v : { 0.2, 0.6, 1.0 })
    {
      for (double g : { 0.1, 0.5, 0.9 })
      {
        auto ref = MakeVolume({ 3, 3, 3 }, 1.0, { { -1, -1, -1 } }, [&](const VolumeType::PointType &) { return v; });
        auto dep = MakeVolume({ 3, 3, 3 }, 1.0, { { -1, -1, -1 } }, [&](const VolumeType::PointType &) { return g; });
        const SliceGeometry geometry =
          MakeSliceGeometry(SliceOrientation::Axial, DomainBox(ref), { { 0, 0, 0 } }, 1.0, true);
        auto slice = FusedSlice(ref, dep, nullptr, geometry, 1.0, map);
        auto picture = [](double grey) {
          auto image = RGBAImageType::New();
          RGBAImageType::RegionType region;
          region.SetSize({ { 1, 1 } });
          image->SetRegions(region);
          image->Allocate();
          itk::RGBAPixel<float> p;
          p[0] = p[1] = p[2] = static_cast<float>(grey);
          p[3] = 1.0f;
          image->FillBuffer(p);
          return image;
        };
        FusionImageFilter::Pointer fusion;
        if (map == FusionColorMapEnums::ColorMap::HSV)
          fusion = HSVFusionImageFilter::New().GetPointer();
        else
          fusion = PerceptualFusionImageFilter::New().GetPointer();
        auto refPicture = picture(v);
        auto depPicture = picture(g);
        fusion->SetReferenceImage(refPicture);
        fusion->SetDependentImage(depPicture);
        fusion->Update();
        RGBImageType::IndexType zero{ { 0, 0 } };
        const auto c3 = fusion->GetOutput()->GetPixel(zero);
        const auto c2 = At(slice, geometry.CursorColumn, geometry.CursorRow);
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(c2[k], c3[k], 1e-6) << map << " " << v << " " << g;
      }
    }
  }
}

// The perceptual slice is the perceptual map of the window/levelled values, grey outside the
// dependent's domain.
TEST(OrthoSlice, PerceptualSliceColoursEqualTheMapAtThePixels)
{
  auto ref = MakeVolume({ 21, 21, 21 }, 1.0, { { -10, -10, -10 } }, [](const VolumeType::PointType & p) {
    return static_cast<float>(RefField({ { p[0], p[1], p[2] } }));
  });
  // The dependent covers x in [-4, 4] only.
  auto dep = MakeVolume({ 9, 21, 21 }, 1.0, { { -4, -10, -10 } }, [](const VolumeType::PointType & p) {
    return static_cast<float>(DepField({ { p[0], p[1], p[2] } }));
  });
  const std::array<double, 3> cursor{ { 0.5, -1.5, 2.0 } };
  const SliceGeometry g = MakeSliceGeometry(SliceOrientation::Axial, DomainBox(ref), cursor, 1.0, true);
  auto slice = FusedSlice(ref, dep, nullptr, g, 0.9, FusionColorMapEnums::ColorMap::Perceptual);
  ASSERT_EQ(g.Width, 20u);
  for (long column : { 0L, 5L, 10L, 13L, 19L })
  {
    const auto p = g.Point(column, g.CursorRow + 1);
    const bool inside = p[0] >= -4.0 && p[0] <= 4.0;
    const auto want = PerceptualFusionColor(RefField(p), inside ? DepField(p) : 0.0, inside, 0.9);
    const auto c = At(slice, column, g.CursorRow + 1);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(c[k], want[k], 1e-5) << column << " " << k;
  }
}

TEST(OrthoSlice, RadiologicalDisplayPutsThePatientsRightOnTheLeft)
{
  const std::array<double, 6> box{ { -10, 10, -20, 20, -5, 5 } };
  const std::array<double, 3> c{ { 1, 2, 3 } };
  const auto axialR = MakeSliceGeometry(SliceOrientation::Axial, box, c, 1.0, true);
  const auto axialN = MakeSliceGeometry(SliceOrientation::Axial, box, c, 1.0, false);
  const auto coronal = MakeSliceGeometry(SliceOrientation::Coronal, box, c, 1.0, true);
  const auto sagittal = MakeSliceGeometry(SliceOrientation::Sagittal, box, c, 1.0, false);
  auto labels = [](const SliceGeometry & g) {
    const auto l = g.EdgeLabels();
    return std::string(l.begin(), l.end());
  };
  EXPECT_EQ(labels(axialR), "RLAP");
  EXPECT_EQ(labels(axialN), "LRAP");
  EXPECT_EQ(labels(coronal), "RLSI");
  EXPECT_EQ(labels(sagittal), "APSI");
  // Radiological: column 0 is the patient's right (-x) face of the box; top row anterior (-y).
  EXPECT_NEAR(axialR.Point(0, 0)[0], -10.0, 1e-9);
  EXPECT_NEAR(axialR.Point(0, 0)[1], -20.0, 1e-9);
  EXPECT_NEAR(axialN.Point(0, 0)[0], 10.0, 1e-9);
  EXPECT_EQ(axialR.Width, 21u);
  EXPECT_EQ(axialR.Height, 41u);
  EXPECT_NEAR(coronal.Point(0, 0)[2], 5.0, 1e-9); // superior at the top
  EXPECT_NEAR(sagittal.Point(0, 0)[1], -20.0, 1e-9); // anterior on the left
}
