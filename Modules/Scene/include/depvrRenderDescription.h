#ifndef depvrRenderDescription_h
#define depvrRenderDescription_h

#include "depvrDependentRenderingImageFilter.h"
#include "depvrGradientWeightingImageFilter.h"
#include "depvrImageTypes.h"
#include "depvrVolumeIO.h"
#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace depvr
{
/** \brief The front ends that render: `depvr render` (a picture and its files), `depvr bench` (a
 * turntable, no outputs of the description's), `depvr pick` (one pixel's ray), `depvr view` (the
 * interactive viewer: every option of render but its output files). An option of the table
 * (depvrRenderOptionTable.h) belongs to some of them. The values are bits (RenderOption::Commands).
 * \ingroup depvrScene */
enum class RenderCommand : unsigned int
{
  /** `depvr render`. */
  Render = 1u,
  /** `depvr bench`. */
  Bench = 2u,
  /** `depvr pick`. */
  Pick = 4u,
  /** `depvr view`. */
  View = 8u
};

/** \brief Defaults derived from the data (documented in `depvr render --help` and docs/conventions.md):
 * percentiles of the volume's finite non-zero voxels. kRefOpacityLowPercentile: where the
 * default reference opacity starts rising from 0 (P10). \ingroup depvrScene */
constexpr double kRefOpacityLowPercentile = 10.0;
/** Where the default reference opacity reaches kRefOpacityDefault (P50). */
constexpr double kRefOpacityHighPercentile = 50.0;
/** The default reference opacity per mm at and above the high percentile (0.6). */
constexpr double kRefOpacityDefault = 0.6; // per mm at and above the high percentile
/** The default dependent sigmoid's offset: P75 of the dependent. */
constexpr double kDepSigmoidOffsetPercentile = 75.0;
/** The default dependent sigmoid's maximum opacity per mm (0.3). */
constexpr double kDepSigmoidMaxDefault = 0.3; // per mm
/** Where the default colour ramps start (P1). */
constexpr double kColorLowPercentile = 1.0;
/** Where the default colour ramps end (P99). */
constexpr double kColorHighPercentile = 99.0;
/** \brief Step bounds, mm: below a tenth of a micron or above a kilometre a step is a typo (and a
 * step of 1e-300 would overflow the sample count); rays of more samples are refused too. kMinimumStepMm: the smallest step, mm (1e-4).
 * \ingroup depvrScene */
constexpr double kMinimumStepMm = 1e-4;
/** The largest step, mm (1e6). */
constexpr double kMaximumStepMm = 1e6;
/** The most samples a ray may take (1e8). */
constexpr double kMaximumSamplesPerRay = 1e8;
/** \brief Default half length of the 3D cursor lines, as a fraction of the picture's width (0.08).
 * \ingroup depvrScene */
constexpr double kCursorLengthFraction = 0.08;

/** \class RenderDescription
 * \brief A render as a user states it: every option of `depvr render`, `bench` and `pick`, in
 * the text and units the command line takes (lengths mm, angles degrees, LPS coordinates,
 * opacities per mm, transfer-function values in the volume's units).
 *
 * The members' initial values are the defaults; the option table (RenderOptionTable) names each
 * member, its help and the commands it belongs to, so the command line, the `--scene` keys and
 * docs/cli.md come from one place. ValidateRenderDescription (depvrRenderScene.h) checks it with
 * the command line's error messages; PrepareRender and RunPreparedRender turn it into pictures.
 * A front end that holds the volumes in memory (Python, a viewer) sets ReferenceImage,
 * DependentImage and TransformObject instead of the paths.
 * \code
 * depvr::RenderDescription d;
 * d.Reference = \"mri.nii.gz\";
 * d.Dependent = \"pet.nii.gz\";
 * d.Output = \"fused.png\";
 * d.Azimuth = 30.0; // degrees
 * \endcode
 * \ingroup depvrScene
 * \sa RenderOptionTable, PrepareRender, RunPreparedRender, ToSceneJson
 */
struct RenderDescription
{
  // Inputs and outputs.
  /** \var RenderDescription::Dependent
   * --dependent: the dependent volume's file or DICOM directory. */
  /** \var RenderDescription::Output
   * --output: the picture (.png) render writes. */
  /** \var RenderDescription::Transform
   * --transform: ITK transform file, reference point -> dependent point (empty: identity). */
  /** --reference: the reference volume's file or DICOM directory (required unless ReferenceImage is set). */
  std::string Reference, Dependent, Output, Transform;
  /** --pixel (pick): "U,V", column and row of the picture, 0,0 at the top left. */
  std::string Pixel; // pick: "U,V"
  // Picture and camera.
  /** \var RenderDescription::Fusion
   * --fusion: hsv | weighted | perceptual (default hsv). */
  /** \var RenderDescription::View
   * --view: right | left | anterior | posterior | superior | inferior (default anterior). */
  /** \var RenderDescription::Size
   * --size: picture size WxH in pixels (default 512x512). */
  /** \var RenderDescription::Shading
   * --shading: on | off, Phong shading of the reference (default on). */
  /** --mode: fused | reference | dependent | independent | intermix | mip | average (default fused). */
  std::string Mode = "fused", Fusion = "hsv", View = "anterior", Size = "512x512", Shading = "on";
  /** \var RenderDescription::Background
   * --background: R,G,B in [0,1], linear, behind both pictures (default 0,0,0). */
  /** \var RenderDescription::DepthLimit
   * --depth-limit: single-pass | two-pass (default single-pass). */
  /** \var RenderDescription::Skipping
   * --skipping: on | off, empty-space skipping (default on; identical pictures). */
  /** \var RenderDescription::Vectorize
   * --vectorize: on | off, four samples at a time where the CPU has AVX2 (default on; identical pictures). */
  /** --weights: WR,WD, weights of the reference and dependent pictures in weighted fusion (default 0.5,0.5). */
  std::string Weights = "0.5,0.5", Background = "0,0,0", DepthLimit = "single-pass", Skipping = "on",
              Vectorize = "on";
  /** \var RenderDescription::Azimuth
   * --azimuth: degrees about the superior axis, after the view (default 0). */
  /** \var RenderDescription::Elevation
   * --elevation: degrees about the screen's horizontal axis, after the azimuth (default 0). */
  /** \var RenderDescription::Zoom
   * --zoom: magnification of the fitted frame, 1e-6 to 1e6 (default 1). */
  /** --saturation: [0,1], HSV saturation where the dependent is defined (default 1). */
  double Saturation = 1.0, Azimuth = 0.0, Elevation = 0.0, Zoom = 1.0;
  /** --pan: X,Y,Z (LPS mm), moves the fitted frame's centre by this vector, its part across the
   * view direction (empty: none; as the viewer's pan, Camera::SetPan). */
  std::string Pan;
  /** --step: sample distance along rays, mm (> 0; default 0.5). */
  double Step = DependentRenderingImageFilter::kStepDefaultMm;
  /** --threshold: accumulated opacity at which a reference ray is opaque, (0,1] (default 0.97). */
  double Threshold = DependentRenderingImageFilter::kTerminationOpacityDefault;
  /** --tolerance: error budget E in grey levels of the 8-bit picture; 0 (default): off, the step as given. */
  double Tolerance = 0.0; // grey levels; 0: off (the step as given)
  /** \var RenderDescription::Diffuse
   * --diffuse: Phong diffuse coefficient (default 0.7). */
  /** \var RenderDescription::Specular
   * --specular: Phong specular coefficient (default 0.3). */
  /** \var RenderDescription::Exponent
   * --exponent: Phong specular exponent (default 20). */
  /** --ambient: Phong ambient coefficient (default 0.2). */
  double Ambient = 0.2, Diffuse = 0.7, Specular = 0.3, Exponent = 20.0;
  // Transfer functions.
  /** \var RenderDescription::RefColor
   * --ref-color: reference colour, "v:r:g:b,..." (empty: the default). */
  /** \var RenderDescription::RefMaterials
   * --ref-materials: reference material weight maps "c:w:a:r:g:b,...", instead of RefOpacity. */
  /** \var RenderDescription::DepOpacity
   * --dep-opacity: dependent opacity per mm, "v:a,...", instead of the sigmoid. */
  /** \var RenderDescription::DepColor
   * --dep-color: dependent colour, "v:r:g:b,..." (empty: the default). */
  /** \var RenderDescription::DepSigmoid
   * --dep-sigmoid: OFFSET,SLOPE of the dependent sigmoid opacity, in the dependent's units (empty: from the data). */
  /** --ref-opacity: reference opacity per mm, "v:a,...", v in the reference's units (empty: the default from the data). */
  std::string RefOpacity, RefColor, RefMaterials, DepOpacity, DepColor, DepSigmoid;
  /** --dep-sigmoid-max: maximum opacity per mm of the dependent sigmoid (default 0.3). */
  double DepSigmoidMax = kDepSigmoidMaxDefault;
  /** \var RenderDescription::OutDependent
   * --output-dependent: the dependent intermediate image (.png, or RGBA .nrrd/.mha). */
  /** \var RenderDescription::OutDepth
   * --output-depth: the termination depth map, mm, NaN where none (.nrrd, .mha, .nii.gz). */
  /** \var RenderDescription::OutTermination
   * --output-termination: the termination points, LPS mm, NaN where none (.nrrd, .mha, .nii.gz). */
  /** \var RenderDescription::Scene
   * --scene: JSON file of option names and values; the command line overrides it. */
  /** --output-reference: the reference intermediate image (.png, or RGBA .nrrd/.mha). */
  std::string OutReference, OutDependent, OutDepth, OutTermination, Scene;
  /** --threads: worker threads (0, the default: all cores). */
  unsigned int Threads = 0;
  /** --progress: report progress on stderr even when it is not a terminal (default off). */
  bool Progress = false;
  // Reading and preprocessing.
  /** \var RenderDescription::DependentFrame
   * --dependent-frame: 0-based frame of a 4D dependent (default 0). */
  /** --reference-frame: 0-based frame of a 4D reference (default 0). */
  uint64_t ReferenceFrame = 0, DependentFrame = 0;
  /** \var RenderDescription::DependentSeries
   * --dependent-series: DICOM series of a dependent directory with several. */
  /** \var RenderDescription::MemoryLimit
   * --memory-limit: largest volume read, as float, e.g. 8G, 512M (default 8G). */
  /** --reference-series: DICOM series of a reference directory with several. */
  std::string ReferenceSeries, DependentSeries, MemoryLimit = "8G";
  /** \var RenderDescription::GradientSigma
   * --gradient-sigma: Gaussian sigma of the gradient, mm (default 1; 0: central differences). */
  /** --gradient-weight: w in [0,1] of the gradient weighting of the reference (default 0: off). */
  double GradientWeight = 0.0, GradientSigma = GradientWeightingImageFilter::kSigmaDefaultMm;
  /** \var RenderDescription::RefWindowMode
   * --ref-window-mode: clamp | zero (default clamp). */
  /** \var RenderDescription::DepWindow
   * --dep-window: LOW,HIGH, window of the dependent in its units, mapped onto [0,1] (empty: none). */
  /** \var RenderDescription::DepWindowMode
   * --dep-window-mode: clamp | zero (default clamp). */
  /** --ref-window: LOW,HIGH, window of the reference in its units, mapped onto [0,1] (empty: none). */
  std::string RefWindow, RefWindowMode = "clamp", DepWindow, DepWindowMode = "clamp";
  // Exploration.
  /** \var RenderDescription::CutBox
   * --cut-box: X0,X1,Y0,Y1,Z0,Z1 (LPS mm): remove the inside, in both volumes. */
  /** \var RenderDescription::SearchDepth
   * --search-depth: MM, composite the dependent only from the reference surface to MM mm below it (empty: off). */
  /** \var RenderDescription::DepComposite
   * --dep-composite: over | intermix | mip | average (default over). */
  /** \var RenderDescription::Cursor
   * --cursor: X,Y,Z (LPS mm) of the 3D cursor (empty: none). */
  /** --clip-box: X0,X1,Y0,Y1,Z0,Z1 (LPS mm): keep only the inside, in both volumes. */
  std::string ClipBox, CutBox, SearchDepth, DepComposite = "over", Cursor;
  /** --clip-plane, repeatable: x>MM, x<MM, y>MM, ... (LPS mm, or 'cursor'): keep that side. */
  std::vector<std::string> ClipPlanes;
  /** --cursor-length: half length of the cursor lines, mm (default 0: 8% of the picture's width). */
  double CursorLength = 0.0;
  /** --with-slices: put the fused axial, coronal and sagittal slices through the cursor beside the picture (default off). */
  bool WithSlices = false;
  /** --display: radiological | neurological, left-right of the slices (default radiological). */
  std::string Display = "radiological";
  // The options given explicitly (long names; AddRenderOptions fills it from the command line and
  // the scene): an explicit --step wins over --tolerance. A front end that sets members directly
  // adds the names it set.
  /** The long names of the options given explicitly. */
  std::set<std::string> Given;
  // Volumes held in memory (not options): used instead of reading Reference, Dependent and
  // Transform when set; the paths then only name them in the sidecar.
  /** \var RenderDescription::DependentImage
   * The dependent volume held in memory; used instead of reading Dependent when set. */
  /** The reference volume held in memory (not an option); used instead of reading Reference when set. */
  VolumeType::ConstPointer ReferenceImage, DependentImage;
  /** The transform held in memory (reference point -> dependent point); used instead of reading Transform when set. */
  AffineTransformType::ConstPointer TransformObject;
};

} // namespace depvr

#endif
