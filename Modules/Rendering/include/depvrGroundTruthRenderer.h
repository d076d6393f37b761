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
 * \ingroup depvrRendering
 * \sa DependentRenderingImageFilter
 */
class GroundTruthRenderer
{
public:
  /** Reference point -> dependent point (rigid or affine, mm). */
  using TransformType = itk::MatrixOffsetTransformBase<double, 3, 3>;

  /** \brief The renderer's parameters, as DependentRenderingImageFilter's. */
  struct Settings
  {
    /** Distance between samples along a ray, mm (default 0.5). */
    double Step = 0.5;
    /** Accumulated opacity at which the reference ray is opaque (default 0.97). */
    double Threshold = 0.97;
    /** Phong shading of the reference (default off). */
    bool Shading = false;
    /** Composite the dependent in front of the termination sample only (default on). */
    bool DepthLimit = true;        // dependent composited in front of the termination sample only
    /** Stop the reference ray at its termination sample (default on). */
    bool EarlyTermination = true;  // stop the reference ray at its termination sample
    /** Phong coefficients where a transfer function has none. */
    PhongParameters Phong;
  };

  /** \brief What one pixel's ray gives. */
  struct Pixel
  {
    /** The reference's premultiplied linear RGBA. */
    std::array<double, 4> Reference{ { 0, 0, 0, 0 } }; // premultiplied RGBA
    /** The dependent's premultiplied linear RGBA. */
    std::array<double, 4> Dependent{ { 0, 0, 0, 0 } };
    /** Termination depth in mm from the entry into the reference domain; NaN: none. */
    double Depth = std::numeric_limits<double>::quiet_NaN(); // mm from the entry; NaN: none
  };

  /** A renderer of the volumes (dependent may be null) with their transfer functions, the camera frame of the picture, the settings and the reference point -> dependent point transform (null: identity). Keeps the pointers: they must outlive it. */
  GroundTruthRenderer(const VolumeType * reference, const VolumeType * dependent, const TransferFunction * refTF,
                      const TransferFunction * depTF, const CameraFrame & frame, const Settings & settings,
                      const TransformType * transform = nullptr);

  /** The pixel (column, row) of the picture. */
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
