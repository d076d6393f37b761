#ifndef depvrDependentRenderingImageFilter_h
#define depvrDependentRenderingImageFilter_h

#include "depvrCamera.h"
#include "depvrClassificationTable.h"
#include "depvrEmptySpaceFootprint.h"
#include "depvrEmptySpaceGrid.h"
#include "depvrImageTypes.h"
#include "depvrTransferFunction.h"
#include "itkImageToImageFilter.h"
#include "itkMatrixOffsetTransformBase.h"
#include <array>
#include <atomic>
#include <vector>

namespace depvr
{
/** \class DependentRenderingEnums
 * \brief The enumerations of DependentRenderingImageFilter: mode, depth limit, dependent compositing.
 * \ingroup depvrRendering */
class DependentRenderingEnums
{
public:
  /** DESIGN.md 2: which intermediate images are made, and whether the depth limit applies. */
  enum class Mode : uint8_t
  {
    /** Reference image and depth-limited dependent image. */
    Fused,      // reference image and depth-limited dependent image
    /** Reference image only. */
    Reference,  // reference image only
    /** Depth-limited dependent image (thesis fig. 5.3c). */
    Dependent,  // depth-limited dependent image (thesis fig. 5.3c)
    /** Dependent image without the depth limit (fig. 5.3a). */
    Independent // dependent image without the depth limit (fig. 5.3a)
  };
  /** How the depth limit is computed; both give bit-identical pictures. */
  enum class DepthLimit : uint8_t
  {
    /** Both volumes on one traversal (thesis 5.1.1.2). */
    SinglePass, // both volumes on one traversal (thesis 5.1.1.2)
    /** The reference pass writes the termination map, the dependent pass reads it (4.3, 5.1.2). */
    TwoPass     // reference pass writes the termination map, dependent pass reads it (4.3, 5.1.2)
  };
  /** How the dependent image is made from the dependent samples of a ray (issue 6, comparison
   * renderings). All but Intermix honour the mode's depth limit, the cutting and the search depth. */
  enum class DependentCompositing : uint8_t
  {
    /** Front-to-back "over" of the dependent's own opacity and colour (default). */
    Over,     // front-to-back "over" of the dependent's own opacity and colour (default)
    /** Opacity of the reference, colour of the dependent (Manssour et al. 2002). */
    Intermix, // opacity of the reference, colour of the dependent (Manssour et al. 2002)
    /** Colour of the largest dependent value (MIP), opacity 1. */
    Maximum,  // colour of the largest dependent value (MIP), opacity 1
    /** Colour of the mean dependent value, opacity 1. */
    Average   // colour of the mean dependent value, opacity 1
  };
};
/** \brief The compositing's command-line name: over, intermix, mip or average.
 * \ingroup depvrRendering */
std::string
ToString(DependentRenderingEnums::DependentCompositing compositing);
/** \brief Writes ToString(compositing).
 * \ingroup depvrRendering */
std::ostream &
operator<<(std::ostream & os, DependentRenderingEnums::DependentCompositing compositing);
/** \brief over | intermix | mip | average; throws std::invalid_argument for other names.
 * \ingroup depvrRendering */
DependentRenderingEnums::DependentCompositing
DependentCompositingFromString(const std::string & name);
/** \brief Writes ToString(mode).
 * \ingroup depvrRendering */
std::ostream &
operator<<(std::ostream & os, DependentRenderingEnums::Mode mode);
/** \brief Writes ToString(limit).
 * \ingroup depvrRendering */
std::ostream &
operator<<(std::ostream & os, DependentRenderingEnums::DepthLimit limit);
/** \brief The mode's command-line name, as ModeFromString reads it.
 * \ingroup depvrRendering */
std::string
ToString(DependentRenderingEnums::Mode mode);
/** \brief The depth limit's command-line name, as DepthLimitFromString reads it.
 * \ingroup depvrRendering */
std::string
ToString(DependentRenderingEnums::DepthLimit limit);
/** \brief The mode of a command-line name; throws std::invalid_argument for unknown names.
 * \ingroup depvrRendering */
DependentRenderingEnums::Mode
ModeFromString(const std::string & name);
/** \brief The depth limit of a command-line name; throws std::invalid_argument for unknown names.
 * \ingroup depvrRendering */
DependentRenderingEnums::DepthLimit
DepthLimitFromString(const std::string & name);

/** \class DependentRenderingImageFilter
 * \brief Dependent volume rendering (thesis chapter 4): ray casts the reference volume, records
 * where each ray becomes opaque, and composites the dependent volume only in front of that wall.
 *
 * Inputs: the reference volume (required) and the dependent volume (required except in
 * Reference mode), each on its own grid; an optional rigid or affine transform maps reference
 * (world) points to dependent points. Both are sampled at the same world positions
 * t_k = t_0 + k * Step along each orthographic ray, t_0 being where the ray enters the
 * reference domain (the box of its first and last voxel centres); samples end where the ray
 * leaves that domain.
 *
 * Sampling is trilinear; opacities are per mm and corrected for the path a sample stands
 * for: Step inside the domain, Step/2 plus the remainder at the domain's faces, so a slab's
 * optical depth does not depend on the step. Compositing is front-to-back "over" with
 * opacity-weighted colours. The reference is Phong-shaded with the light at the camera on the
 * normalised negative gradient (central differences, world mm); the dependent is not shaded.
 * The reference ray terminates at the first sample with accumulated opacity >= Threshold; the
 * dependent ray composites the samples before it, and stops on its own when its opacity reaches
 * Threshold.
 *
 * Outputs (all Size[0] x Size[1], row 0 at the top):
 *  0 reference image, premultiplied linear RGBA;
 *  1 dependent image, premultiplied linear RGBA;
 *  2 termination depth in mm from the entry into the reference domain (NaN where none);
 *  3 termination point, LPS mm (NaN where none).
 *
 * NaN and +-Inf voxels are empty: opacity 0 whatever the transfer function (conventions.md).
 * The filter is a pure function of its inputs and parameters; results do not depend on the
 * number of threads or work units. The picture's rows are split into NumberOfWorkUnits pieces
 * (ProcessObject's setting): rays differ in length, so several pieces per thread keep the threads
 * busy to the end of a frame (depvr's commands use 32 per thread, up to ITK's 128 in all).
 *
 * Parameters (defaults): Camera and ReferenceTransferFunction (required), DependentTransferFunction
 * (required with a dependent), Size (512 x 512 pixels), Step (0.5 mm), Threshold (0.97), opacity
 * floors (1e-7 per mm), Shading (on), Phong (PhongParameters), Mode (Fused), DepthLimit
 * (SinglePass), clip and cut boxes (none), SearchDepth (infinite: off), DependentCompositing (Over),
 * EmptySpaceSkipping and Vectorized (on).
 * \code
 * auto renderer = depvr::DependentRenderingImageFilter::New();
 * renderer->SetReferenceImage(mri);
 * renderer->SetDependentImage(pet);
 * renderer->SetTransform(mriToPet); // reference LPS mm -> dependent LPS mm
 * renderer->SetCamera(camera);
 * renderer->SetReferenceTransferFunction(mriFunction);
 * renderer->SetDependentTransferFunction(petFunction);
 * renderer->SetStep(0.5); // mm
 * auto fusion = depvr::HSVFusionImageFilter::New();
 * fusion->SetReferenceImage(renderer->GetReferenceOutput());
 * fusion->SetDependentImage(renderer->GetDependentOutput());
 * fusion->Update();
 * \endcode
 * \ingroup depvrRendering
 * \sa Camera, ClassificationTable, HSVFusionImageFilter, WeightedFusionImageFilter
 */
class DependentRenderingImageFilter : public itk::ImageToImageFilter<VolumeType, RGBAImageType>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(DependentRenderingImageFilter);
  using Self = DependentRenderingImageFilter;
  using Superclass = itk::ImageToImageFilter<VolumeType, RGBAImageType>;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(DependentRenderingImageFilter, itk::ImageToImageFilter);

  /** The reference point -> dependent point transform (rigid or affine, mm). */
  using TransformType = itk::MatrixOffsetTransformBase<double, 3, 3>;
  /** The picture size in pixels, columns x rows. */
  using SizeType = itk::Size<2>;
  /** Fused, Reference, Dependent or Independent. */
  using ModeEnum = DependentRenderingEnums::Mode;
  /** SinglePass or TwoPass. */
  using DepthLimitEnum = DependentRenderingEnums::DepthLimit;

  /** Default Threshold: the accumulated opacity at which a ray is opaque (0.97). */
  static constexpr double kTerminationOpacityDefault = 0.97;
  /** Default Step in mm (0.5). */
  static constexpr double kStepDefaultMm = 0.5;

  /** The reference volume (input 0, e.g. MRI; required), on its own grid, LPS mm. */
  void
  SetReferenceImage(const VolumeType * image);
  /** The reference volume. */
  const VolumeType *
  GetReferenceImage() const;
  /** The dependent volume (input 1, e.g. PET; required except in Reference mode), on its own grid. */
  void
  SetDependentImage(const VolumeType * image);
  /** The dependent volume. */
  const VolumeType *
  GetDependentImage() const;

  /** Reference point -> dependent point; nullptr (default) is the identity. */
  void
  SetTransform(const TransformType * transform);
  /** Reference point -> dependent point; nullptr is the identity. */
  itkGetConstObjectMacro(Transform, TransformType);

  /** The camera (required); its changes update the filter. */
  itkSetObjectMacro(Camera, Camera);
  /** The camera. */
  itkGetModifiableObjectMacro(Camera, Camera);
  /** The reference's transfer function (required): value -> opacity per mm and colours. */
  itkSetObjectMacro(ReferenceTransferFunction, TransferFunction);
  /** The reference's transfer function. */
  itkGetModifiableObjectMacro(ReferenceTransferFunction, TransferFunction);
  /** The dependent's transfer function (required with a dependent volume). */
  itkSetObjectMacro(DependentTransferFunction, TransferFunction);
  /** The dependent's transfer function. */
  itkGetModifiableObjectMacro(DependentTransferFunction, TransferFunction);

  /** Picture size in pixels (default 512 x 512). */
  itkSetMacro(Size, SizeType);
  /** Picture size in pixels. */
  itkGetConstMacro(Size, SizeType);
  /** Distance between samples along a ray, mm (> 0; default kStepDefaultMm, 0.5). */
  itkSetMacro(Step, double);
  /** Distance between samples along a ray, mm. */
  itkGetConstMacro(Step, double);
  /** Opacity floors per mm of the reference and the dependent (default
   * ClassificationTable::kOpacityFloorPerMm, the pictures of the model): opacities below them are
   * 0, so that skipping leaps over faint tails (ToleranceSettings chooses them for
   * --tolerance). A dependent whose transfer function is visible everywhere stays "defined" for
   * the fusion wherever its ray meets its domain (its image's alpha is then at least
   * kDefinedAlpha), as it is without the floor. */
  itkSetMacro(ReferenceOpacityFloor, double);
  /** The reference's opacity floor, per mm. */
  itkGetConstMacro(ReferenceOpacityFloor, double);
  /** The dependent's opacity floor, per mm (default ClassificationTable::kOpacityFloorPerMm; see ReferenceOpacityFloor). */
  itkSetMacro(DependentOpacityFloor, double);
  /** The dependent's opacity floor, per mm. */
  itkGetConstMacro(DependentOpacityFloor, double);
  /** The dependent image's alpha where only the floor made its ray transparent (see above). */
  static constexpr float kDefinedAlpha = 1e-30f;
  /** Accumulated opacity at which a ray is opaque, in (0, 1] (default kTerminationOpacityDefault, 0.97). */
  itkSetMacro(Threshold, double);
  /** Accumulated opacity at which a ray is opaque. */
  itkGetConstMacro(Threshold, double);
  /** Phong shading of the reference (default on); off: the unshaded colours. */
  itkSetMacro(Shading, bool);
  /** Whether the reference is Phong-shaded. */
  itkGetConstMacro(Shading, bool);
  /** ShadingOn() and ShadingOff(). */
  itkBooleanMacro(Shading);
  /** Phong coefficients of the reference where its transfer function has none (default PhongParameters: 0.2, 0.7, 0.3, exponent 20). */
  void
  SetPhong(const PhongParameters & phong);
  /** Phong coefficients of the reference. */
  const PhongParameters &
  GetPhong() const
  {
    return m_Phong;
  }
  /** Which intermediate images are made and whether the depth limit applies (default Fused). */
  itkSetEnumMacro(Mode, ModeEnum);
  /** Which intermediate images are made. */
  itkGetConstMacro(Mode, ModeEnum);
  /** How the depth limit is computed (default SinglePass); both give bit-identical pictures. */
  itkSetEnumMacro(DepthLimit, DepthLimitEnum);
  /** How the depth limit is computed. */
  itkGetConstMacro(DepthLimit, DepthLimitEnum);
  /** In Dependent and Independent modes the reference colour is not needed for the picture;
   * turn this on to have output 0 filled all the same. */
  itkSetMacro(ReferenceColorRequired, bool);
  /** Whether output 0 is filled in Dependent and Independent modes. */
  itkGetConstMacro(ReferenceColorRequired, bool);
  /** ReferenceColorRequiredOn() and ReferenceColorRequiredOff(). */
  itkBooleanMacro(ReferenceColorRequired);

  /** Axis-aligned box in LPS mm, {X0, X1, Y0, Y1, Z0, Z1}; infinite bounds are allowed. */
  using BoxType = std::array<double, 6>;
  /** Cutting (issue 6), on both volumes and so on termination. Samples keep their positions
   * t_k = t_0 + k * Step (t_0 the entry into the reference domain); a sample whose position lies
   * outside the clip box (faces included in the box) or inside the cut box (faces included in
   * the cut) is removed: it has no opacity in either volume. Removed samples do not change the
   * path weights of the others, so the cut face is placed to within one step. Default: the
   * clip box is all of space and there is no cut box. Axis-aligned clip planes are clip boxes
   * with infinite bounds on the other sides. */
  void
  SetClipBox(const BoxType & box);
  /** The clip box, LPS mm {X0, X1, Y0, Y1, Z0, Z1}. */
  const BoxType &
  GetClipBox() const
  {
    return m_ClipBox;
  }
  /** A cut box with X0 > X1 (the default) removes nothing. */
  void
  SetCutBox(const BoxType & box);
  /** The cut box, LPS mm {X0, X1, Y0, Y1, Z0, Z1}. */
  const BoxType &
  GetCutBox() const
  {
    return m_CutBox;
  }
  /** Surface search depth, mm (issue 6; default +infinity: off). The dependent is composited only
   * over the samples k with k_s <= k and (k - k_s) * Step < SearchDepth, k_s being the reference
   * surface: the first sample with reference opacity > 0 (after cutting). So 0 shows no
   * dependent, and a ray without a reference surface shows none. The mode's depth limit applies
   * as well. Uses the two-pass traversal. */
  itkSetMacro(SearchDepth, double);
  /** Surface search depth, mm. */
  itkGetConstMacro(SearchDepth, double);
  /** Over, Intermix, Maximum or Average. */
  using DependentCompositingEnum = DependentRenderingEnums::DependentCompositing;
  /** How the dependent image is made from the ray's dependent samples (default Over). */
  itkSetEnumMacro(DependentCompositing, DependentCompositingEnum);
  /** How the dependent image is made. */
  itkGetConstMacro(DependentCompositing, DependentCompositingEnum);

  /** \brief What one pixel's ray meets (depvr pick): computed by the same code as the picture. */
  struct PickResult
  {
    /** Whether the ray meets the reference domain. */
    bool Hit{ false };              // the ray meets the reference domain
    /** Whether the reference ray became opaque. */
    bool Terminated{ false };       // the reference ray became opaque
    /** Termination depth in mm from the entry into the reference domain. */
    double DepthMm{ 0.0 };          // termination depth from the entry into the reference domain
    /** Termination point, LPS mm. */
    Vector3d TerminationPoint{ { 0, 0, 0 } };
    /** Index of the first sample with reference opacity > 0 (-1: none). */
    long SurfaceSample{ -1 };       // first sample with reference opacity > 0
    /** Dependent values (finite ones, trilinear) over the visible samples: those the dependent
     * image composites (in front of the termination in limited modes, after cutting, within the
     * search depth). */
    long DependentCount{ 0 };
    /** The largest of those dependent values, in the dependent's units. */
    double DependentMaximum{ 0.0 };
    /** The mean of those dependent values, in the dependent's units. */
    double DependentMean{ 0.0 };
  };
  /** Traces the ray of one pixel with the current parameters (updates the output information). */
  PickResult
  Pick(unsigned int column, unsigned int row);

  /** Output 0: the reference image, premultiplied linear RGBA. */
  RGBAImageType *
  GetReferenceOutput();
  /** Output 1: the dependent image, premultiplied linear RGBA. */
  RGBAImageType *
  GetDependentOutput();
  /** Output 2: termination depth in mm from the entry into the reference domain (NaN where none). */
  FloatImageType *
  GetTerminationDepthOutput();
  /** Output 3: termination point, LPS mm (NaN where none). */
  PointImageType *
  GetTerminationPointOutput();

  /** The frame of the last update (valid after UpdateOutputInformation). */
  const CameraFrame &
  GetCameraFrame() const
  {
    return m_Frame;
  }
  /** Samples taken in the last update, per volume: the work measure of benchmarks. */
  uint64_t
  GetReferenceSampleCount() const
  {
    return m_ReferenceSamples.load();
  }
  /** Dependent samples taken in the last update. */
  uint64_t
  GetDependentSampleCount() const
  {
    return m_DependentSamples.load();
  }
  /** Milliseconds of the last update spent in precomputation (tables, block grids). */
  itkGetConstMacro(PrecomputeMilliseconds, double);
  /** Milliseconds of the last update's reference pass (both volumes in single-pass mode) and
   * dependent pass (0 in single-pass mode). */
  itkGetConstMacro(ReferencePassMilliseconds, double);
  /** Milliseconds of the last update's dependent pass (0 in single-pass mode). */
  itkGetConstMacro(DependentPassMilliseconds, double);
  /** Whether the last update traversed both volumes in one pass (false: a reference pass, then a
   * dependent pass when there is a dependent). The search depth and the comparison compositings
   * need the whole reference ray first, whatever the depth limit asks. */
  itkGetConstMacro(UsedSinglePass, bool);
  /** Whether the last update located four samples at a time: Vectorized, AVX2, skipping on, a
   * reference of fewer than 2^30 voxels stored x fastest, and either a single pass over a pair on
   * one voxel grid or a reference pass. */
  itkGetConstMacro(UsedVectorized, bool);
  /** Fractions of blocks found empty by the last update (0 without skipping). */
  itkGetConstMacro(ReferenceEmptyFraction, double);
  /** Fraction of the dependent's blocks found empty by the last update. */
  itkGetConstMacro(DependentEmptyFraction, double);
  /** The surface cells the last update's reference (or pair) footprint took its depths from: 0
   * on a classification's first frame, without skipping, or where the blocks' depths serve. */
  std::size_t
  GetFootprintSurfaceCells() const
  {
    return m_ReferenceFootprint.GetNumberOfSurfaceCells();
  }

  /** Leap over blocks of 4^3 cells that the transfer functions make transparent (default on);
   * pictures are bit-identical either way. */
  itkSetMacro(EmptySpaceSkipping, bool);
  /** Whether empty blocks are leapt over. */
  itkGetConstMacro(EmptySpaceSkipping, bool);
  /** EmptySpaceSkippingOn() and EmptySpaceSkippingOff(). */
  itkBooleanMacro(EmptySpaceSkipping);

  /** Locate and interpolate four samples of a ray at once where the CPU has AVX2 (default on);
   * pictures are bit-identical either way. */
  itkSetMacro(Vectorized, bool);
  /** Whether four samples are located at once where the CPU has AVX2. */
  itkGetConstMacro(Vectorized, bool);
  /** VectorizedOn() and VectorizedOff(). */
  itkBooleanMacro(Vectorized);

  /** Asks a running update to stop (from another thread, or from a progress observer): the pieces
   * of the picture not yet started are skipped, and Update throws itk::ProcessAborted once every
   * started piece has finished (ITK's own AbortGenerateData is checked by its progress reporter
   * while pieces may still be queued, so the renderer keeps its own flag). Python's Ctrl-C. The
   * cancelled update clears it. */
  void
  Cancel()
  {
    m_Cancelled = true;
  }

  /** The world points whose projection frames the picture: the reference domain's corners. */
  static std::vector<Vector3d>
  DomainCorners(const VolumeType * image);

  /** The latest modification time of the filter, its camera, transfer functions and transform. */
  itk::ModifiedTimeType
  GetMTime() const override;

protected:
  DependentRenderingImageFilter();
  ~DependentRenderingImageFilter() override = default;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

  /** An output's index. */
  using DataObjectPointerArraySizeType = itk::ProcessObject::DataObjectPointerArraySizeType;
  using Superclass::MakeOutput;
  /** Outputs 0 and 1 are RGBA images, 2 a float image, 3 an image of points. */
  itk::DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;

  /** The inputs live on their own grids: no check that they occupy the same space. */
  void
  VerifyInputInformation() ITKv5_CONST override
  {}
  /** Throws itk::ExceptionObject without a camera or a reference transfer function, or for a step that is not a positive number of mm, among other checks. */
  void
  VerifyPreconditions() ITKv5_CONST override;
  /** The outputs' grid: Size pixels of the camera frame fitted to the reference domain's corners. */
  void
  GenerateOutputInformation() override;
  /** Requests the whole of every input volume. */
  void
  GenerateInputRequestedRegion() override;
  /** Requests the whole of all four outputs. */
  void
  EnlargeOutputRequestedRegion(itk::DataObject * output) override;
  /** Renders the outputs. */
  void
  GenerateData() override;

private:
  /** A volume's min/max block grid, kept across updates while the volume is unchanged: a
   * turntable or a transfer-function edit reuses it. */
  struct GridCache
  {
    detail::EmptySpaceGrid Grid;
    const VolumeType * Source{ nullptr };
    itk::ModifiedTimeType Time{ 0 };
  };
  static detail::EmptySpaceGrid &
  UpdateGrid(GridCache & cache, const VolumeType * image);

  TransformType::ConstPointer m_Transform;
  Camera::Pointer m_Camera;
  TransferFunction::Pointer m_ReferenceTransferFunction;
  TransferFunction::Pointer m_DependentTransferFunction;
  SizeType m_Size;
  double m_Step{ kStepDefaultMm };
  double m_ReferenceOpacityFloor{ ClassificationTable::kOpacityFloorPerMm };
  double m_DependentOpacityFloor{ ClassificationTable::kOpacityFloorPerMm };
  double m_Threshold{ kTerminationOpacityDefault };
  bool m_Shading{ true };
  PhongParameters m_Phong;
  ModeEnum m_Mode{ ModeEnum::Fused };
  DepthLimitEnum m_DepthLimit{ DepthLimitEnum::SinglePass };
  bool m_ReferenceColorRequired{ false };
  BoxType m_ClipBox;
  BoxType m_CutBox;
  double m_SearchDepth;
  DependentCompositingEnum m_DependentCompositing{ DependentCompositingEnum::Over };

  CameraFrame m_Frame;
  std::atomic<uint64_t> m_ReferenceSamples{ 0 };
  std::atomic<uint64_t> m_DependentSamples{ 0 };
  double m_PrecomputeMilliseconds{ 0.0 };

  bool m_EmptySpaceSkipping{ true };
  bool m_Vectorized{ true };
  double m_ReferencePassMilliseconds{ 0.0 };
  double m_DependentPassMilliseconds{ 0.0 };
  std::atomic<bool> m_Cancelled{ false };
  bool m_UsedSinglePass{ false };
  bool m_UsedVectorized{ false };
  double m_ReferenceEmptyFraction{ 0.0 };
  double m_DependentEmptyFraction{ 0.0 };
  /** A table is rebuilt only when its function (pointer or MTime), the step or Phong change. */
  struct TableCache
  {
    ClassificationTable Table;
    const TransferFunction * Function{ nullptr };
    itk::ModifiedTimeType Time{ 0 };
    double Step{ 0.0 };
    double Floor{ 0.0 };
    PhongParameters Phong;
  };
  const ClassificationTable &
  UpdateTable(TableCache & cache, const TransferFunction & function, double floorPerMm);
  TableCache m_ReferenceTable;
  TableCache m_DependentTable;

  /** FlatGradientThreshold of the reference, kept until the image changes (a scan of it). */
  struct FlatCache
  {
    const VolumeType * Source{ nullptr };
    itk::ModifiedTimeType Time{ 0 };
    double Threshold{ 0.0 };
  };
  FlatCache m_ReferenceFlat;
  /** The dependent's finite value range, for the opacity floor's "defined" rule. */
  struct RangeCache
  {
    const VolumeType * Source{ nullptr };
    itk::ModifiedTimeType Time{ 0 };
    double Lower{ 0.0 };
    double Upper{ -1.0 };
  };
  RangeCache m_DependentRange;
  GridCache m_ReferenceGrid;
  GridCache m_DependentGrid;
  detail::EmptySpaceGrid m_PairGrid; // empty where both are, in the reference's layout
  detail::EmptySpaceGrid m_DependentMappedGrid; // the dependent on its own grid, in the reference's layout
  detail::EmptySpaceFootprint m_ReferenceFootprint;
  detail::EmptySpaceFootprint m_DependentFootprint;
};

} // namespace depvr

#endif
