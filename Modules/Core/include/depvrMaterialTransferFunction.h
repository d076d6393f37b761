#ifndef depvrMaterialTransferFunction_h
#define depvrMaterialTransferFunction_h

#include "depvrTransferFunction.h"
#include <vector>

namespace depvr
{
/** \class MaterialTransferFunction
 * \brief Material weight maps of the thesis' first prototype (section 5.1.1.2, eq. 5.1).
 *
 * Each material has a centre c and width w in value units: its weight for value v is
 * p(v) = max(0, 1 - |c - v| / w). Where the weights of all materials sum above 1 they are
 * scaled down to sum to 1 (the thesis' normalisation). Opacity is the weighted sum of the
 * materials' opacities (per mm); colours are opacity-weighted averages of the materials'
 * colours, so a material that is transparent does not tint its neighbours.
 *
 * \ingroup depvrCore
 * \sa TransferFunction
 */
class MaterialTransferFunction : public TransferFunction
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(MaterialTransferFunction);
  using Self = MaterialTransferFunction;
  using Superclass = TransferFunction;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(MaterialTransferFunction, TransferFunction);

  /** \brief One material: its value window (Center, Width) and its Phong colours and opacity. */
  struct Material
  {
    /** Ambient colour (default 0.2 grey). */
    std::array<double, 3> Ambient{ { 0.2, 0.2, 0.2 } };
    /** Diffuse colour (default 0.7 grey). */
    std::array<double, 3> Diffuse{ { 0.7, 0.7, 0.7 } };
    /** Specular colour (default 0.3 grey). */
    std::array<double, 3> Specular{ { 0.3, 0.3, 0.3 } };
    /** Specular exponent (default 20). */
    double SpecularExponent = 20.0;
    /** Opacity per mm, in [0,1] (default 1). */
    double Opacity = 1.0; // per mm
    /** The value of full weight c, in the volume's units (default 0). */
    double Center = 0.0;
    /** The half-width w of the weight's tent, in the volume's units, > 0 (default 1). */
    double Width = 1.0;
  };

  /** Throws itk::ExceptionObject for non-positive widths or out-of-range numbers. */
  void
  AddMaterial(const Material & material);
  /** Removes every material. */
  void
  ClearMaterials();
  /** The materials in the order added. */
  const std::vector<Material> &
  GetMaterials() const
  {
    return m_Materials;
  }

  /** Normalised weight of each material at value v. */
  std::vector<double>
  EvaluateWeights(double value) const;

  Classification
  Evaluate(double value, const PhongParameters & phong) const override;
  void
  GetValueRange(double & lower, double & upper) const override;

protected:
  MaterialTransferFunction() = default;
  ~MaterialTransferFunction() override = default;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  std::vector<Material> m_Materials;
};

} // namespace depvr

#endif
