#ifndef depvrSigmoidTransferFunction_h
#define depvrSigmoidTransferFunction_h

#include "depvrPiecewiseLinearTransferFunction.h"
#include <cmath>

namespace depvr
{
/** \class SigmoidTransferFunction
 * \brief The thesis' S-shaped dependent opacity (section 5.2.3):
 * f(x) = amax * (1 + tanh(slope * (x - offset))) / 2, opacity per mm; colour linear between
 * control points (white when none are set, see SetColorPoints).
 *
 * Few samples of high dependent value are opaque, the large low-valued regions nearly
 * transparent, so cold regions do not occlude hot ones.
 *
 * A sigmoid is never exactly 0, so a volume with noise in its background is nowhere empty for
 * skipping. With a finite LowerCutoff c the opacity is exactly 0 at and below c and
 * amax * (f(x) - f(c)) / (amax - f(c)) above it: continuous at c, the same maximum far above
 * (the default transfer functions put c at the estimated background threshold).
 *
 * \code
 * auto tf = depvr::SigmoidTransferFunction::New();
 * tf->SetMaximumOpacity(0.1); // per mm
 * tf->SetOffset(5000.0);      // dependent units, half the maximum there
 * tf->SetSlope(0.002);        // per dependent unit
 * \endcode
 * \ingroup depvrCore
 * \sa TransferFunction, PiecewiseLinearTransferFunction
 */
class SigmoidTransferFunction : public TransferFunction
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(SigmoidTransferFunction);
  using Self = SigmoidTransferFunction;
  using Superclass = TransferFunction;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(SigmoidTransferFunction, TransferFunction);

  /** Opacity per mm reached far above the offset, clamped to [0,1] (default 1). */
  itkSetClampMacro(MaximumOpacity, double, 0.0, 1.0);
  /** Opacity per mm reached far above the offset. */
  itkGetConstMacro(MaximumOpacity, double);
  /** Steepness, per value unit; negative slopes make low values opaque (default 1). */
  itkSetMacro(Slope, double);
  /** Steepness, per value unit. */
  itkGetConstMacro(Slope, double);
  /** Value at which the opacity is half the maximum, in the volume's units (default 0). */
  itkSetMacro(Offset, double);
  /** Value at which the opacity is half the maximum. */
  itkGetConstMacro(Offset, double);
  /** Value at and below which the opacity is exactly 0 (default -infinity: none). */
  itkSetMacro(LowerCutoff, double);
  /** Value at and below which the opacity is exactly 0. */
  itkGetConstMacro(LowerCutoff, double);

  /** The colour control points v:r:g:b (as PiecewiseLinearTransferFunction::SetColorPoints). */
  void
  SetColorPoints(std::vector<PiecewiseLinearTransferFunction::ColorPoint> points);

  /** Opacity per mm at `value`, the cutoff applied. */
  double
  EvaluateOpacity(double value) const;
  Classification
  Evaluate(double value, const PhongParameters & phong) const override;
  void
  GetValueRange(double & lower, double & upper) const override;
  /** The cutoff, where the opacity's slope jumps (none without one). */
  std::vector<double>
  GetBreakpoints() const override;

protected:
  SigmoidTransferFunction();
  ~SigmoidTransferFunction() override = default;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  double m_MaximumOpacity{ 1.0 };
  double m_Slope{ 1.0 };
  double m_Offset{ 0.0 };
  double m_LowerCutoff{ -HUGE_VAL };
  PiecewiseLinearTransferFunction::Pointer m_Color;
};

} // namespace depvr

#endif
