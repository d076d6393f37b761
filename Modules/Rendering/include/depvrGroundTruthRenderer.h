#ifndef depvrGroundTruthRenderer_h
#define depvrGroundTruthRenderer_h

#include "depvrCamera.h"
#include "depvrImageTypes.h"
#include "depvrTransferFunction.h"
#include "itkMatrixOffsetTransformBase.h"
#include <array>
#include <limits>
#include <vector>

namespace depvr
{
/** \class GroundTruthRenderer
 * \brief The optical model of DESIGN.md computed plainly in double precision: the transfer
 * functions evaluated directly (no table), ITK's own world -> index mapping, per-sample domain
 * tests, no skipping, and (optionally) no early termination: the reference ray runs to the end of
 * the domain while its termination sample is still recorded for the depth limit.
 *
 * Deliberately shares no code with DependentRenderingImageFilter's inner loop, so that tests and
 * `depvr bench --accuracy` can measure the renderer against it. Slow by design.
 *
 * \sa DependentRenderingImageFilter
 */
class GroundTruthRenderer
{
public:
  using TransformType = itk::MatrixOffsetTransformBase<double, 3, 3>;

  struct Settings
  {
    double Step = 0.5;
    double Threshold = 0.97;
    bool Shading = false;
    bool DepthLimit = true;        // dependent composited in front of the termination sample only
    bool EarlyTermination = true;  // stop the reference ray at its termination sample
    PhongParameters Phong;
  };

  struct Pixel
  {
    std::array<double, 4> Reference{ { 0, 0, 0, 0 } }; // premultiplied RGBA
    std::array<double, 4> Dependent{ { 0, 0, 0, 0 } };
    double Depth = std::numeric_limits<double>::quiet_NaN(); // mm from the entry; NaN: none
  };

  GroundTruthRenderer(const VolumeType * reference, const VolumeType * dependent, const TransferFunction * refTF,
                      const TransferFunction * depTF, const CameraFrame & frame, const Settings & settings,
                      const TransformType * transform = nullptr);

  Pixel
  Render(unsigned int column, unsigned int row) const;

  /** All pixels, row-major, computed on all threads. */
  std::vector<Pixel>
  RenderAll() const;

private:
  double
  ValueAt(const VolumeType * image, const Vector3d & p) const;
  std::array<double, 3>
  GradientAt(const Vector3d & p) const;
  void
  ComputeGradients();

  const VolumeType * m_Reference;
  const VolumeType * m_Dependent;
  const TransferFunction * m_RefTF;
  const TransferFunction * m_DepTF;
  CameraFrame m_Frame;
  Settings m_Settings;
  const TransformType * m_Transform;
  std::vector<double> m_Gradient;
  double m_Flat{ 0.0 }; // gradients up to this have no normal (FlatGradientThreshold), as in depvr
};

} // namespace depvr

#endif
