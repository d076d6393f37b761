// The VTK bridge: conversions that keep the geometry exactly, the camera read from a vtkCamera,
// and the bridge inside a VTK render window against `depvr render` (the executable), bit for bit.
#include "depvrVTKCameraPose.h"
#include "depvrVTKImageConversion.h"
#include "depvrVolumeIO.h"
#include "vtkDependentRenderingFilter.h"

#include "itkImageRegionIteratorWithIndex.h"
#include "vtkCamera.h"
#include "vtkImageActor.h"
#include "vtkImageMapper3D.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkNew.h"
#include "vtkPNGReader.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "nlohmann/json.hpp"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

namespace
{
using depvr::VolumeType;

/** 7 x 5 x 4 voxels of random values, spacing (0.7, 1.3, 2.1), rotated 30 deg about (1, 2, 3). */
VolumeType::Pointer
ObliqueVolume()
{
  auto v = VolumeType::New();
  VolumeType::SizeType size{ { 7, 5, 4 } };
  v->SetRegions(size);
  v->Allocate();
  const double spacing[3] = { 0.7, 1.3, 2.1 };
  v->SetSpacing(spacing);
  const double origin[3] = { -12.25, 3.5, 101.125 };
  v->SetOrigin(origin);
  // Rodrigues' rotation matrix, written out independently of depvr's camera.
  const double n = std::sqrt(14.0), x = 1 / n, y = 2 / n, z = 3 / n;
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6), t = 1 - c;
  VolumeType::DirectionType d;
  d[0][0] = t * x * x + c;     d[0][1] = t * x * y - s * z; d[0][2] = t * x * z + s * y;
  d[1][0] = t * x * y + s * z; d[1][1] = t * y * y + c;     d[1][2] = t * y * z - s * x;
  d[2][0] = t * x * z - s * y; d[2][1] = t * y * z + s * x; d[2][2] = t * z * z + c;
  v->SetDirection(d);
  std::mt19937 random(7);
  std::uniform_real_distribution<float> value(-1000.0f, 1000.0f);
  for (itk::ImageRegionIteratorWithIndex<VolumeType> it(v, v->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(value(random));
  }
  return v;
}

TEST(VTKImageConversion, ObliqueVolumeRoundTripsExactly)
{
  const auto volume = ObliqueVolume();
  const auto image = depvr::VolumeToVTK(volume);
  int extent[6];
  image->GetExtent(extent);
  EXPECT_EQ(extent[1], 6);
  EXPECT_EQ(extent[3], 4);
  EXPECT_EQ(extent[5], 3);
  EXPECT_EQ(image->GetScalarType(), VTK_FLOAT);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_EQ(image->GetOrigin()[i], volume->GetOrigin()[i]);
    EXPECT_EQ(image->GetSpacing()[i], volume->GetSpacing()[i]);
    for (int j = 0; j < 3; ++j)
    {
      EXPECT_EQ(image->GetDirectionMatrix()->GetElement(i, j), volume->GetDirection()[i][j]) << i << "," << j;
    }
  }
  EXPECT_EQ(0, std::memcmp(image->GetScalarPointer(), volume->GetBufferPointer(), 7 * 5 * 4 * sizeof(float)));

  const auto back = depvr::VolumeFromVTK(image);
  EXPECT_EQ(back->GetLargestPossibleRegion(), volume->GetLargestPossibleRegion());
  EXPECT_EQ(back->GetOrigin(), volume->GetOrigin());
  EXPECT_EQ(back->GetSpacing(), volume->GetSpacing());
  EXPECT_EQ(back->GetDirection(), volume->GetDirection());
  EXPECT_EQ(0, std::memcmp(back->GetBufferPointer(), volume->GetBufferPointer(), 7 * 5 * 4 * sizeof(float)));
  // The copy is the volume's own: the VTK image may go.
  EXPECT_NE(static_cast<const void *>(back->GetBufferPointer()), image->GetScalarPointer());
}

TEST(VTKImageConversion, VTKAndITKPlaceEveryVoxelAtTheSameLPSPoint)
{
  // The direction matrix is not transposed on the way: both libraries put voxel (i, j, k) at
  // origin + D diag(spacing) (i, j, k).
  const auto volume = ObliqueVolume();
  const auto image = depvr::VolumeToVTK(volume);
  for (int k = 0; k < 4; k += 3)
    for (int j = 0; j < 5; j += 4)
      for (int i = 0; i < 7; i += 6)
      {
        VolumeType::IndexType index{ { i, j, k } };
        VolumeType::PointType p;
        volume->TransformIndexToPhysicalPoint(index, p);
        double q[3];
        const double ijk[3] = { double(i), double(j), double(k) };
        image->TransformContinuousIndexToPhysicalPoint(ijk, q);
        for (int a = 0; a < 3; ++a)
        {
          EXPECT_NEAR(q[a], p[a], 1e-12) << i << " " << j << " " << k;
        }
      }
}

TEST(VTKImageConversion, OtherScalarTypesAreCastToFloat)
{
  vtkNew<vtkImageData> image;
  image->SetExtent(0, 2, 0, 1, 0, 0);
  image->AllocateScalars(VTK_SHORT, 1);
  auto * p = static_cast<short *>(image->GetScalarPointer());
  for (int i = 0; i < 6; ++i)
  {
    p[i] = static_cast<short>(100 * i - 300);
  }
  const auto volume = depvr::VolumeFromVTK(image);
  VolumeType::IndexType index{ { 2, 1, 0 } };
  EXPECT_EQ(volume->GetPixel(index), 200.0f);
}

TEST(VTKImageConversion, AnExtentNotAtZeroMovesTheOriginToItsFirstVoxel)
{
  vtkNew<vtkImageData> image;
  image->SetExtent(2, 4, 3, 4, 1, 2);
  image->SetOrigin(10.0, 20.0, 30.0);
  image->SetSpacing(0.5, 2.0, 4.0);
  image->SetDirectionMatrix(0, -1, 0, 1, 0, 0, 0, 0, 1); // 90 degrees about z
  image->AllocateScalars(VTK_FLOAT, 1);
  static_cast<float *>(image->GetScalarPointer())[0] = 42.0f;
  const auto volume = depvr::VolumeFromVTK(image);
  EXPECT_EQ(volume->GetLargestPossibleRegion().GetIndex(), (VolumeType::IndexType{ { 0, 0, 0 } }));
  EXPECT_EQ(volume->GetLargestPossibleRegion().GetSize(), (VolumeType::SizeType{ { 3, 2, 2 } }));
  // Voxel (2, 3, 1) of VTK: origin + D (0.5 * 2, 2 * 3, 4 * 1) = (10 - 6, 20 + 1, 30 + 4).
  EXPECT_NEAR(volume->GetOrigin()[0], 4.0, 1e-12);
  EXPECT_NEAR(volume->GetOrigin()[1], 21.0, 1e-12);
  EXPECT_NEAR(volume->GetOrigin()[2], 34.0, 1e-12);
  EXPECT_EQ(volume->GetPixel({ { 0, 0, 0 } }), 42.0f);
}

TEST(VTKImageConversion, ImagesOfSeveralComponentsAreRefused)
{
  vtkNew<vtkImageData> image;
  image->SetExtent(0, 1, 0, 1, 0, 1);
  image->AllocateScalars(VTK_FLOAT, 3);
  EXPECT_THROW(depvr::VolumeFromVTK(image), std::invalid_argument);
  vtkNew<vtkImageData> empty;
  EXPECT_THROW(depvr::VolumeFromVTK(empty), std::invalid_argument);
}

/** An anterior camera (at -y looking +y, superior up) turned the VTK way. */
void
AnteriorCamera(vtkCamera * camera, const double center[3], double azimuth, double elevation)
{
  camera->SetFocalPoint(center[0], center[1], center[2]);
  camera->SetPosition(center[0], center[1] - 500.0, center[2]);
  camera->SetViewUp(0, 0, 1);
  camera->Azimuth(azimuth);
  camera->Elevation(elevation);
  camera->OrthogonalizeViewUp();
}

TEST(VTKCameraPose, TurnedVTKCameraGivesTheCommandLineAngles)
{
  const double center[3] = { 1, 2, 3 };
  vtkNew<vtkCamera> camera;
  AnteriorCamera(camera, center, 30.0, 20.0);
  camera->ParallelProjectionOn();
  camera->SetParallelScale(64.0);
  const auto pose = depvr::PoseFromVTKCamera(camera, 256);
  EXPECT_EQ(pose.Azimuth, 30.0);
  EXPECT_EQ(pose.Elevation, 20.0);
  EXPECT_EQ(pose.Roll, 0.0);
  EXPECT_EQ(pose.PixelSpacing, 0.5);
  EXPECT_EQ(pose.Center[2], 3.0);
  // And the axes depvr's camera derives from them are VTK's.
  auto c = depvr::Camera::New();
  depvr::ApplyPose(pose, c);
  depvr::Vector3d d, up, right;
  c->GetAxes(d, up, right);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(d[i], camera->GetDirectionOfProjection()[i], 1e-12);
    EXPECT_NEAR(up[i], camera->GetViewUp()[i], 1e-12);
  }
}

TEST(VTKCameraPose, RollIsTheTurnOfViewUpAboutTheDirection)
{
  const double center[3] = { 0, 0, 0 };
  vtkNew<vtkCamera> camera;
  AnteriorCamera(camera, center, -40.0, 10.0);
  camera->Roll(25.0);
  const auto pose = depvr::PoseFromVTKCamera(camera, 100);
  EXPECT_EQ(pose.Azimuth, -40.0);
  EXPECT_EQ(pose.Elevation, 10.0);
  auto c = depvr::Camera::New();
  depvr::ApplyPose(pose, c);
  depvr::Vector3d d, up, right;
  c->GetAxes(d, up, right);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(up[i], camera->GetViewUp()[i], 1e-12) << "roll " << pose.Roll;
  }
  EXPECT_NEAR(std::abs(pose.Roll), 25.0, 1e-9);
}

#ifdef DEPVR_EXECUTABLE
int
RunShell(const std::string & command)
{
  return std::system(command.c_str());
}

nlohmann::json
ReadJson(const std::string & path)
{
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The bridge inside a render window, the camera the window's renderer's, against the executable
// with the equivalent options: three cameras, one oblique with zoom.
TEST(VTKBridgeInRenderWindow, PictureIsTheCommandLinesBitForBit)
{
  const std::string dir = DEPVR_WORK_DIR "/vtkbridge";
  const std::string depvr = DEPVR_EXECUTABLE;
  ASSERT_EQ(RunShell("rm -rf " + dir + " && mkdir -p " + dir), 0);
  ASSERT_EQ(RunShell(depvr + " phantom pots --output-dir " + dir + " --size 32 > /dev/null"), 0);
  const std::string ref = dir + "/reference.nii.gz", dep = dir + "/dependent.nii.gz";

  // The volumes reach the bridge through VTK, as an application holds them.
  auto reference = depvr::VolumeToVTK(depvr::ReadVolume(ref));
  auto dependent = depvr::VolumeToVTK(depvr::ReadVolume(dep));

  vtkNew<vtkRenderWindow> window;
  window->SetSize(256, 128);
  window->SetOffScreenRendering(1);
  vtkNew<vtkRenderer> scene;   // the application's 3D renderer, whose camera the bridge follows
  vtkNew<vtkRenderer> picture; // the bridge's picture behind it
  picture->SetLayer(0);
  picture->InteractiveOff();
  scene->SetLayer(1);
  window->SetNumberOfLayers(2);
  window->AddRenderer(picture);
  window->AddRenderer(scene);

  vtkNew<depvr::vtkDependentRenderingFilter> bridge;
  bridge->SetInputData(0, reference);
  bridge->SetInputData(1, dependent);
  bridge->SetOutputSize(window->GetSize());
  bridge->SetCamera(scene->GetActiveCamera());
  vtkNew<vtkImageActor> actor;
  actor->GetMapper()->SetInputConnection(bridge->GetOutputPort(0));
  picture->AddActor(actor);

  struct Case
  {
    double Azimuth, Elevation, Zoom;
  };
  int n = 0;
  for (const Case & c : { Case{ 0, 0, 1 }, Case{ -90, 0, 1 }, Case{ 30, 20, 1.5 } })
  {
    const std::string out = dir + "/cli" + std::to_string(n++) + ".png";
    ASSERT_EQ(RunShell(depvr + " render --reference " + ref + " --dependent " + dep + " -o " + out +
                  " --size 256x128 --view anterior --azimuth " + std::to_string(c.Azimuth) + " --elevation " +
                  std::to_string(c.Elevation) + " --zoom " + std::to_string(c.Zoom)),
              0);
    // The application frames its camera as the command line did (the sidecar's camera): the
    // focal point at the picture's centre, half the height (64 pixels) as parallel scale.
    const auto camera = ReadJson(out.substr(0, out.size() - 4) + ".json")["camera"];
    const auto center = camera["center_lps_mm"].get<std::vector<double>>();
    const double spacing = camera["pixel_spacing_mm"].get<double>();
    vtkCamera * active = scene->GetActiveCamera();
    AnteriorCamera(active, center.data(), c.Azimuth, c.Elevation);
    active->ParallelProjectionOn();
    active->SetParallelScale(64.0 * spacing);
    window->Render(); // updates the bridge through the image actor

    vtkNew<vtkPNGReader> png;
    png->SetFileName(out.c_str());
    png->Update();
    vtkImageData * expected = png->GetOutput();
    vtkImageData * actual = bridge->GetPictureOutput();
    ASSERT_EQ(actual->GetNumberOfScalarComponents(), 3);
    ASSERT_EQ(expected->GetNumberOfScalarComponents(), 3);
    ASSERT_EQ(actual->GetNumberOfPoints(), 256 * 128);
    ASSERT_EQ(expected->GetNumberOfPoints(), 256 * 128);
    const auto * a = static_cast<const unsigned char *>(actual->GetScalarPointer());
    const auto * e = static_cast<const unsigned char *>(expected->GetScalarPointer());
    int differing = 0, lit = 0;
    for (int i = 0; i < 256 * 128 * 3; ++i)
    {
      differing += a[i] != e[i];
      lit += e[i] != 0;
    }
    EXPECT_EQ(differing, 0) << "azimuth " << c.Azimuth << " elevation " << c.Elevation << " zoom " << c.Zoom;
    EXPECT_GT(lit, 256 * 128 / 10) << "the phantom fills the picture";
    // The intermediate images and the depth are on the further ports, of the picture's size.
    EXPECT_EQ(bridge->GetReferenceOutput()->GetNumberOfScalarComponents(), 4);
    EXPECT_EQ(bridge->GetDependentOutput()->GetNumberOfScalarComponents(), 4);
    EXPECT_EQ(bridge->GetDepthOutput()->GetNumberOfPoints(), 256 * 128);
  }
}
#endif
} // namespace
