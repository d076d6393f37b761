#ifndef depvrPiecewiseLinearTransferFunction_h
#define depvrPiecewiseLinearTransferFunction_h

#include "depvrTransferFunction.h"
#include <string>
#include <vector>

namespace depvr
{
/** \class PiecewiseLinearTransferFunction
 * \brief Opacity per mm and colour, each linear between control points (v:a and v:r:g:b).
 *
 * Constant beyond the first and last control point. With no opacity points the opacity is 0;
 * with no colour points the colour is white. Ambient and diffuse colours are the colour scaled
 * by the Phong coefficients; the specular colour is white scaled by the specular coefficient.
 *
 * \code
 * auto tf = depvr::PiecewiseLinearTransferFunction::New();
 * tf->SetOpacityPoints(depvr::ParseOpacityPoints("0:0,100:0.05")); // grey levels : opacity per mm
 * tf->SetColorPoints(depvr::ParseColorPoints("0:0:0:0,100:1:1:1"));
 * \endcode
 * \ingroup depvrCore
 * \sa TransferFunction, ParseOpacityPoints, ParseColorPoints
 */
class PiecewiseLinearTransferFunction : public TransferFunction
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PiecewiseLinearTransferFunction);
  using Self = PiecewiseLinearTransferFunction;
  using Superclass = TransferFunction;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(PiecewiseLinearTransferFunction, TransferFunction);

  /** \brief An opacity control point v:a. */
  struct OpacityPoint
  {
    /** The value, in the volume's units. */
    double Value;
    /** Opacity per mm at that value, in [0,1]. */
    double Opacity;
  };
  /** \brief A colour control point v:r:g:b. */
  struct ColorPoint
  {
    /** The value, in the volume's units. */
    double Value;
    /** The colour at that value (r, g, b in [0,1]). */
    std::array<double, 3> Color;
  };

  /** Points are sorted by value; throws itk::ExceptionObject on opacity outside [0,1],
   * colour outside [0,1] or non-finite numbers. */
  void
  SetOpacityPoints(std::vector<OpacityPoint> points);
  /** The colour control points; sorted by value; the same checks as SetOpacityPoints. */
  void
  SetColorPoints(std::vector<ColorPoint> points);
  /** The opacity control points, sorted by value. */
  const std::vector<OpacityPoint> &
  GetOpacityPoints() const
  {
    return m_OpacityPoints;
  }
  /** The colour control points, sorted by value. */
  const std::vector<ColorPoint> &
  GetColorPoints() const
  {
    return m_ColorPoints;
  }

  /** Opacity per mm at `value` (0 without opacity points). */
  double
  EvaluateOpacity(double value) const;
  /** The colour at `value` (white without colour points). */
  std::array<double, 3>
  EvaluateColor(double value) const;

  Classification
  Evaluate(double value, const PhongParameters & phong) const override;
  void
  GetValueRange(double & lower, double & upper) const override;
  /** The values of the opacity points. */
  std::vector<double>
  GetBreakpoints() const override;

protected:
  PiecewiseLinearTransferFunction() = default;
  ~PiecewiseLinearTransferFunction() override = default;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  std::vector<OpacityPoint> m_OpacityPoints;
  std::vector<ColorPoint> m_ColorPoints;
};

/** \brief Parses "v:a,v:a,..." (the --ref-opacity syntax). Throws std::invalid_argument with a
 * message naming the offending item.
 * \ingroup depvrCore */
std::vector<PiecewiseLinearTransferFunction::OpacityPoint>
ParseOpacityPoints(const std::string & text);
/** \brief Parses "v:r:g:b,..." (the --ref-color syntax). Throws std::invalid_argument as ParseOpacityPoints.
 * \ingroup depvrCore */
std::vector<PiecewiseLinearTransferFunction::ColorPoint>
ParseColorPoints(const std::string & text);

} // namespace depvr

#endif
