#ifndef depvrPotsPhantom_h
#define depvrPotsPhantom_h

#include "depvrImageTypes.h"
#include "itkObject.h"
#include "itkObjectFactory.h"
#include <vector>

namespace depvr
{
/** \class PotsPhantom
 * \brief The thesis' artificial pair (section 5.1.1.2): two pots with a heat source in each,
 * surrounded by a cooling system.
 *
 * Reference (density): two hollow cylinders open at the top (superior, +z) with a bottom,
 * value 1, centred at x = -+28 mm, surrounded by a grid of thinner tubes (value 0.6) in front of
 * (y = -36 mm, anterior) and behind (y = +36 mm) them; shapes are anti-aliased over one voxel.
 * Dependent (temperature): steady heat equation div(k grad T) = 0 with conductivity
 * k = max(reference, kMinimumConductivity), T = 1 held in a 10 mm cube at each pot's centre and
 * T = 0 on the faces of the box; solved by red-black SOR, coarse-to-fine over three
 * resolutions, until the relative residual ||r|| / ||r_0|| falls below Tolerance.
 *
 * Both volumes span a 128 mm cube centred on the origin, identity direction (LPS); size N gives
 * 128 / N mm voxels.
 *
 * \sa DependentRenderingImageFilter
 */
class PotsPhantom : public itk::Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PotsPhantom);
  using Self = PotsPhantom;
  using Superclass = itk::Object;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(PotsPhantom, itk::Object);

  static constexpr double kExtentMm = 128.0;
  static constexpr double kMinimumConductivity = 0.05;
  static constexpr double kPotValue = 1.0;
  static constexpr double kTubeValue = 0.6;

  /** Voxels per axis (>= 8; default 128). */
  itkSetMacro(Size, unsigned int);
  itkGetConstMacro(Size, unsigned int);
  /** Relative residual at which the solver stops (default 1e-5). */
  itkSetMacro(Tolerance, double);
  itkGetConstMacro(Tolerance, double);
  /** Sweeps allowed per resolution (default 5000). */
  itkSetMacro(MaximumIterations, unsigned int);
  itkGetConstMacro(MaximumIterations, unsigned int);

  /** Builds both volumes; throws itk::ExceptionObject for sizes below 8. */
  void
  Generate();

  VolumeType *
  GetReference() const
  {
    return m_Reference;
  }
  VolumeType *
  GetDependent() const
  {
    return m_Dependent;
  }
  /** Relative residual reached at the finest resolution. */
  itkGetConstMacro(FinalResidual, double);
  /** Sweeps per resolution, coarse to fine. */
  const std::vector<unsigned int> &
  GetIterations() const
  {
    return m_Iterations;
  }

  /** The reference density at a point (mm), anti-aliased over width mm: the analytic model
   * that the volume samples. */
  static double
  Density(double x, double y, double z, double width);
  /** True inside a heat-source cube. */
  static bool
  InSource(double x, double y, double z);

protected:
  PotsPhantom() = default;
  ~PotsPhantom() override = default;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  unsigned int m_Size{ 128 };
  double m_Tolerance{ 1e-5 };
  unsigned int m_MaximumIterations{ 5000 };
  double m_FinalResidual{ 0.0 };
  std::vector<unsigned int> m_Iterations;
  VolumeType::Pointer m_Reference;
  VolumeType::Pointer m_Dependent;
};

} // namespace depvr

#endif
