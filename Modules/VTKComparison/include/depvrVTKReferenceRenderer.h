#ifndef depvrVTKReferenceRenderer_h
#define depvrVTKReferenceRenderer_h

#include "depvrCamera.h"
#include "depvrImageTypes.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include <vector>

namespace depvr
{
/** What VTK produced for one configuration. */
struct VTKRenderResult
{
  RGBImageType::Pointer Picture; // linear RGB in [0,1], row 0 at the top, over black
  double FirstMilliseconds = 0.0; // first render (VTK computes its normals then)
  std::vector<double> Milliseconds; // the timed renders after the first
  std::vector<double> CpuMilliseconds; // their process CPU time, all threads (this process only)
};

/** \brief Renders the reference volume alone with VTK 9.1's vtkFixedPointVolumeRayCastMapper,
 * with the same transfer function (opacity per mm: ScalarOpacityUnitDistance 1), Phong
 * coefficients, orthographic frame and sample distance as depvr, offscreen: the side-by-side
 * yardstick of `depvr bench --vtk`. Needs an X display (run under xvfb-run). The volume's
 * direction must be a signed permutation-free diagonal (axis flips are undone by reordering
 * voxels); throws UserError otherwise or when VTK is unavailable. */
VTKRenderResult
RenderReferenceWithVTK(const VolumeType * image, const PiecewiseLinearTransferFunction & function,
                       const CameraFrame & frame, double sampleDistance, bool shading, const PhongParameters & phong,
                       unsigned int threads, unsigned int repeats);

/** The checks of RenderReferenceWithVTK that need no rendering (an X display, a diagonal
 * direction), so that `bench --vtk` refuses before its turntable rather than after it. Throws
 * UserError. */
void
CheckVTKComparison(const VolumeType * image);

/** True when this build links VTK. */
bool
VTKComparisonAvailable();

} // namespace depvr

#endif
