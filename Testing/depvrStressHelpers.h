#ifndef depvrStressHelpers_h
#define depvrStressHelpers_h

// Helpers of the stress, convergence and leak tests (issue 5): synthetic volumes, renders
// through the filter, checks that outputs are finite, and comparison with the independent
// double-precision renderer of depvrReferenceRenderer.h (which stays untouched here).

#include "depvrDependentRenderingImageFilter.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrReferenceRenderer.h"
#include "depvrTestVolumes.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "gtest/gtest.h"
#include <cmath>
#include <functional>
#include <string>

namespace depvr
{
namespace stress
{
using Filter = DependentRenderingImageFilter;
using Mode = DependentRenderingEnums::Mode;

/** A volume of n voxels with the given spacing, centred on the world origin, f at voxel centres. */
inline VolumeType::Pointer
MakeVolume(const std::array<unsigned, 3> & n, const std::array<double, 3> & spacing,
           const std::function<float(const VolumeType::IndexType &, const VolumeType::PointType &)> & f)
{
  return testing::MakeVolumeAt(n, spacing, f);
}

inline VolumeType::Pointer
Constant(const std::array<unsigned, 3> & n, const std::array<double, 3> & spacing, float value)
{
  return MakeVolume(n, spacing, [value](const VolumeType::IndexType &, const VolumeType::PointType &) { return value; });
}

/** Opacity ramp (v0, a0) -> (v1, a1) per mm; colour ramp c0 -> c1 grey. */
inline PiecewiseLinearTransferFunction::Pointer
Ramp(double v0, double a0, double v1, double a1, double c0 = 1.0, double c1 = 1.0)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { v0, a0 }, { v1, a1 } });
  f->SetColorPoints({ { v0, { { c0, c0, c0 } } }, { v1, { { c1, 0.5 * c1, 1.0 - c1 } } } });
  return f;
}

/** The documented meaning of non-finite voxels (conventions.md): a sample whose value is not finite is
 * empty. Wraps a function for the reference renderer, which has no such rule of its own. */
inline testing::WrappedTransferFunction::Pointer
FiniteOnly(const TransferFunction * inner)
{
  auto f = testing::WrappedTransferFunction::New();
  f->Set(inner, [](double value, const PhongParameters & phong, const TransferFunction & function) {
    return std::isfinite(value) ? function.Evaluate(value, phong) : Classification{};
  });
  return f;
}

struct RenderSetup
{
  CameraEnums::View View = CameraEnums::View::Anterior;
  double Azimuth = 0.0;
  double Elevation = 0.0;
  double Zoom = 1.0;
  unsigned Width = 8;
  unsigned Height = 8;
  double Step = 0.5;
  double Threshold = 0.97;
  bool Shading = false;
  Mode RenderMode = Mode::Fused;
};

inline Filter::Pointer
Render(const VolumeType * ref, const VolumeType * dep, const TransferFunction * rtf, const TransferFunction * dtf,
       const RenderSetup & s)
{
  auto camera = Camera::New();
  camera->SetView(s.View);
  camera->SetAzimuth(s.Azimuth);
  camera->SetElevation(s.Elevation);
  camera->SetZoom(s.Zoom);
  auto f = Filter::New();
  f->SetReferenceImage(ref);
  if (dep)
  {
    f->SetDependentImage(dep);
  }
  f->SetCamera(camera);
  f->SetReferenceTransferFunction(const_cast<TransferFunction *>(rtf));
  f->SetDependentTransferFunction(const_cast<TransferFunction *>(dtf));
  Filter::SizeType size{ { s.Width, s.Height } };
  f->SetSize(size);
  f->SetStep(s.Step);
  f->SetThreshold(s.Threshold);
  f->SetShading(s.Shading);
  f->SetMode(dep ? s.RenderMode : Mode::Reference);
  f->SetReferenceColorRequired(true);
  f->Update();
  return f;
}

/** No NaN or Inf in the RGBA outputs, components in [0, 1] (up to float rounding); the
 * termination maps are NaN exactly where the reference ray did not reach the threshold.
 * Returns the number of violations (each one reported once per kind). */
inline int
CheckOutputsFinite(Filter * f, double threshold, const std::string & what)
{
  int bad = 0;
  const auto n = f->GetReferenceOutput()->GetBufferedRegion().GetNumberOfPixels();
  const auto * ref = f->GetReferenceOutput()->GetBufferPointer();
  const auto * dep = f->GetDependentOutput()->GetBufferPointer();
  const float * depth = f->GetTerminationDepthOutput()->GetBufferPointer();
  const auto * point = f->GetTerminationPointOutput()->GetBufferPointer();
  bool reportedRange = false, reportedMap = false;
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int k = 0; k < 4; ++k)
    {
      for (float x : { ref[i][k], dep[i][k] })
      {
        if (!std::isfinite(x) || x < -1e-6f || x > 1.0f + 1e-5f)
        {
          if (!reportedRange)
          {
            ADD_FAILURE() << what << ": pixel " << i << " component " << k << " = " << x;
          }
          reportedRange = true;
          ++bad;
        }
      }
    }
    const bool terminated = ref[i][3] >= static_cast<float>(threshold);
    const bool mapOk = terminated ? (std::isfinite(depth[i]) && depth[i] >= 0.0f && std::isfinite(point[i][0]) &&
                                     std::isfinite(point[i][1]) && std::isfinite(point[i][2]))
                                  : (std::isnan(depth[i]) && std::isnan(point[i][0]) && std::isnan(point[i][1]) &&
                                     std::isnan(point[i][2]));
    if (!mapOk)
    {
      if (!reportedMap)
      {
        ADD_FAILURE() << what << ": pixel " << i << " opacity " << ref[i][3] << " depth " << depth[i];
      }
      reportedMap = true;
      ++bad;
    }
  }
  return bad;
}

/** Largest absolute difference between the filter's RGBA outputs and the reference renderer
 * over every stride-th pixel in both directions; depth differences beyond one step count
 * as 1 (a termination at another sample). */
struct Difference
{
  double Color = 0.0;      // max over R, G, B, A of both images
  double DepthSteps = 0.0; // max |depth - reference depth| / step
  int TerminationMismatch = 0;
};

inline Difference
CompareWithReference(Filter * f, const VolumeType * ref, const VolumeType * dep, const TransferFunction * rtf,
                     const TransferFunction * dtf, const RenderSetup & s, unsigned stride = 1)
{
  testing::ReferenceSettings settings;
  settings.Step = s.Step;
  settings.Threshold = s.Threshold;
  settings.Shading = s.Shading;
  settings.DepthLimit = s.RenderMode != Mode::Independent;
  const bool withDependent = dep && s.RenderMode != Mode::Reference;
  testing::ReferenceRenderer reference(ref, withDependent ? dep : nullptr, rtf, dtf, f->GetCameraFrame(), settings);
  Difference d;
  for (unsigned j = 0; j < s.Height; j += stride)
  {
    for (unsigned i = 0; i < s.Width; i += stride)
    {
      const testing::ReferencePixel p = reference.Render(i, j);
      RGBAImageType::IndexType idx{ { i, j } };
      const auto a = f->GetReferenceOutput()->GetPixel(idx);
      const auto b = f->GetDependentOutput()->GetPixel(idx);
      for (int k = 0; k < 4; ++k)
      {
        d.Color = std::max(d.Color, std::abs(a[k] - p.Reference[k]));
        if (withDependent)
        {
          d.Color = std::max(d.Color, std::abs(b[k] - p.Dependent[k]));
        }
      }
      FloatImageType::IndexType fi{ { i, j } };
      const float depth = f->GetTerminationDepthOutput()->GetPixel(fi);
      if (std::isnan(depth) != std::isnan(p.Depth))
      {
        ++d.TerminationMismatch;
      }
      else if (!std::isnan(depth))
      {
        d.DepthSteps = std::max(d.DepthSteps, std::abs(depth - p.Depth) / s.Step);
      }
    }
  }
  return d;
}

} // namespace stress
} // namespace depvr

#endif
