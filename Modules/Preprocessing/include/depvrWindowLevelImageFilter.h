#ifndef depvrWindowLevelImageFilter_h
#define depvrWindowLevelImageFilter_h

#include "itkImageToImageFilter.h"
#include <ostream>
#include <string>

namespace depvr
{
/** \class WindowLevelEnums
 * \brief The two window/level functions of the thesis (section 5.2.4).
 * \ingroup depvrPreprocessing */
class WindowLevelEnums
{
public:
  /** How values outside the window map. */
  enum class Mode
  {
    /** Fig. 5.12: values below the window map to 0, above it to 1. */
    Clamp,
    /** Fig. 5.13: values outside the window map to 0 (e.g. white matter above a grey-matter window). */
    ZeroOutside
  };
};
/** "clamp" or "zero". */
std::ostream &
operator<<(std::ostream & os, WindowLevelEnums::Mode mode);
/** "clamp" or "zero"; throws std::invalid_argument. */
WindowLevelEnums::Mode
WindowLevelModeFromString(const std::string & name);

/** \class WindowLevelImageFilter
 * \brief Maps the window [Lower, Upper] of the input linearly onto [0, 1].
 *
 * Inside the window out = (v - Lower) / (Upper - Lower). Outside it, Clamp mode gives 0 below and 1
 * above (thesis fig. 5.12); ZeroOutside mode gives 0 on both sides (fig. 5.13). The window is in
 * the input's own units; Level = (Lower + Upper) / 2, Window = Upper - Lower (> 0). NaN stays NaN.
 * One filter for the 3D reference and dependent volumes and the 2D slice views; instantiated for
 * float images of 2 and 3 dimensions.
 *
 * Input: the image (SetInput). Output: the windowed image, same grid (GetOutput()). Parameters:
 * Lower (default 0), Upper (default 1), Mode (default Clamp); `depvr render --ref-window L,U`.
 * \code
 * auto window = depvr::WindowLevelImageFilter<depvr::VolumeType>::New();
 * window->SetInput(mri);
 * window->SetWindowLevel(400.0, 200.0);
 * window->Update();
 * \endcode
 * \ingroup depvrPreprocessing
 * \sa GradientWeightingImageFilter
 */
template <typename TImage>
class WindowLevelImageFilter : public itk::ImageToImageFilter<TImage, TImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(WindowLevelImageFilter);
  using Self = WindowLevelImageFilter;
  using Superclass = itk::ImageToImageFilter<TImage, TImage>;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(WindowLevelImageFilter, itk::ImageToImageFilter);

  /** The input and output image type (float, 2 or 3 dimensions). */
  using ImageType = TImage;
  /** A region of the image. */
  using RegionType = typename TImage::RegionType;
  /** Clamp or ZeroOutside. */
  using ModeEnum = WindowLevelEnums::Mode;

  /** The window's low end, in the input's units (default 0). */
  itkSetMacro(Lower, double);
  /** The window's low end. */
  itkGetConstMacro(Lower, double);
  /** The window's high end, in the input's units, above Lower (default 1). */
  itkSetMacro(Upper, double);
  /** The window's high end. */
  itkGetConstMacro(Upper, double);
  /** What values outside the window become (default Clamp). */
  itkSetEnumMacro(Mode, ModeEnum);
  /** What values outside the window become. */
  itkGetEnumMacro(Mode, ModeEnum);

  /** Window (width) and level (centre), the radiologists' parametrisation. */
  void
  SetWindowLevel(double window, double level)
  {
    this->SetLower(level - 0.5 * window);
    this->SetUpper(level + 0.5 * window);
  }

  /** The function itself, for one value. */
  static double
  Map(double v, double lower, double upper, ModeEnum mode);

protected:
  WindowLevelImageFilter();
  ~WindowLevelImageFilter() override = default;
  /** Checks the window (Upper > Lower, both finite). */
  void
  BeforeThreadedGenerateData() override;
  /** Maps one region of the output. */
  void
  DynamicThreadedGenerateData(const RegionType & region) override;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  double m_Lower{ 0.0 };
  double m_Upper{ 1.0 };
  ModeEnum m_Mode{ ModeEnum::Clamp };
};

/** One volume through the window [lower, upper] onto [0,1] (clamp or zero outside), as a new
 * image detached from the pipeline: what render and the slice views apply to their inputs. */
itk::Image<float, 3>::Pointer
ApplyWindowLevel(const itk::Image<float, 3> * image, double lower, double upper, WindowLevelEnums::Mode mode);

} // namespace depvr

#endif
