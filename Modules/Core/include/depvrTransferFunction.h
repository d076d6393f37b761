#ifndef depvrTransferFunction_h
#define depvrTransferFunction_h

#include "itkObject.h"
#include "itkObjectFactory.h"
#include <array>
#include <vector>

namespace depvr
{
/** \brief Phong coefficients used where a transfer function does not carry its own (DESIGN.md 2).
 * \ingroup depvrCore */
struct PhongParameters
{
  /** Ambient coefficient (default 0.2). */
  double Ambient = 0.2;
  /** Diffuse coefficient (default 0.7). */
  double Diffuse = 0.7;
  /** Specular coefficient (default 0.3). */
  double Specular = 0.3;
  /** Specular exponent (default 20). */
  double Exponent = 20.0;
};

/** \brief What a transfer function assigns to one value: opacity per mm of ray path, the unshaded
 * colour, and the Phong terms (colours not premultiplied by opacity).
 * \ingroup depvrCore */
struct Classification
{
  /** Opacity per mm of ray path, in [0,1] (default 0). */
  double Opacity = 0.0; // per mm, in [0,1]
  /** The unshaded colour (r, g, b, 0 to 1). */
  std::array<double, 3> Color{ { 0, 0, 0 } };
  /** The Phong ambient colour. */
  std::array<double, 3> Ambient{ { 0, 0, 0 } };
  /** The Phong diffuse colour. */
  std::array<double, 3> Diffuse{ { 0, 0, 0 } };
  /** The Phong specular colour. */
  std::array<double, 3> Specular{ { 0, 0, 0 } };
  /** The Phong specular exponent (default 1). */
  double Exponent = 1.0;
};

/** \class TransferFunction
 * \brief Maps a voxel value (in the volume's own units) to opacity per mm and colours.
 *
 * The renderer never calls Evaluate per sample: it builds a ClassificationTable once per
 * render over GetValueRange() and interpolates in it. Values outside the range take the value
 * at the nearest end.
 *
 * \ingroup depvrCore
 * \sa ClassificationTable, PiecewiseLinearTransferFunction, SigmoidTransferFunction,
 * MaterialTransferFunction
 */
class TransferFunction : public itk::Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TransferFunction);
  using Self = TransferFunction;
  using Superclass = itk::Object;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkTypeMacro(TransferFunction, itk::Object);

  /** What the function assigns to `value` (in the volume's units); `phong` gives the Phong coefficients where the function has none of its own. */
  virtual Classification
  Evaluate(double value, const PhongParameters & phong) const = 0;

  /** The interval outside which the function is constant. */
  virtual void
  GetValueRange(double & lower, double & upper) const = 0;

  /** Values where the opacity's slope may jump (its control points). The ClassificationTable
   * puts an entry on as many as it can, so that a value there reads the opacity exactly instead
   * of a blend across the kink, which matters most where the opacity reaches 1; none by default.
   * (Colour kinks are left out: their blend is invisible.) */
  virtual std::vector<double>
  GetBreakpoints() const
  {
    return {};
  }

protected:
  TransferFunction() = default;
  ~TransferFunction() override = default;
};

} // namespace depvr

#endif
