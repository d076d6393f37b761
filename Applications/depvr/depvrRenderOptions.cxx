// depvr render, bench and pick: the CLI11 options and their help (depvrRenderInternal.h).
#include "depvrRenderInternal.h"

#include "depvrCLI.h"

namespace depvr
{
namespace render_detail
{
namespace
{
const char * kDefaultsHelp = R"(
Default transfer functions, from percentiles P of the volume's finite non-zero voxels:
  reference opacity  P10:0, P50:0.6 per mm          reference colour  P1:0.3 grey -> P99:white
  dependent opacity  sigmoid, offset P75, slope 4/(P95-P50) (4/(P99-P1) if tied), maximum 0.3 per mm
  dependent colour   P1:black -> P99:white (the grey level that HSV fusion turns into hue)
Where the two percentiles of a ramp coincide at v (a 0/1 mask), the ramp runs from the volume's
minimum (0 for a mask) up to v, so that v is opaque and white.
Opacity is per mm of ray path (DESIGN.md); v in the volume's own units.
With --ref-window/--dep-window or --gradient-weight, the volume is first mapped onto [0,1]
(window/level: clamp = thesis fig. 5.12, zero = fig. 5.13; gradient weighting: thesis 5.2.4,
(1-w) N(reference) + w N(|grad G_sigma * reference|)) and v refers to that [0,1] volume; the
default transfer functions are then taken from its percentiles.
)";
} // namespace

void
DeclareRenderOptions(CLI::App & app, RenderOptions & o, BenchOptions * bench, PickRequest * pick)
{
  app.footer(kDefaultsHelp);
  app.add_option("--reference,-r", o.Reference, "reference volume (NIfTI, NRRD, MetaImage)")->required();
  app.add_option("--dependent,-d", o.Dependent, "dependent volume (needed except in --mode reference)");
  if (pick)
  {
    app.add_option("--pixel", pick->Pixel, "U,V: column and row of the picture (0,0 at the top left)")->required();
  }
  else if (!bench)
  {
    app.add_option("--output,-o", o.Output, "picture to write (.png; a .json sidecar goes beside it)")->required();
  }
  else
  {
    AddBenchOptions(app, *bench);
  }
  app.add_option("--mode", o.Mode,
                 "fused | reference | dependent | independent | intermix | mip | average (the last three: "
                 "comparison renderings of the dependent, in front of the wall)")
    ->capture_default_str();
  app.add_option("--fusion", o.Fusion,
                 "hsv | weighted | perceptual (fused mode; perceptual: CIELAB lightness from the reference, "
                 "the dependent as hue, sRGB picture; also the slice panel's map)")
    ->capture_default_str();
  app.add_option("--saturation", o.Saturation,
                 "where the dependent is defined, [0,1]: HSV saturation (perceptual: fraction of the map's chroma)")
    ->capture_default_str();
  app.add_option("--weights", o.Weights, "WR,WD: weights of the reference and dependent pictures (weighted fusion)")
    ->capture_default_str();
  app.add_option("--view", o.View, "right | left | anterior | posterior | superior | inferior")->capture_default_str();
  app.add_option("--azimuth", o.Azimuth, "degrees about the superior axis, after the view")->capture_default_str();
  app.add_option("--elevation", o.Elevation, "degrees about the screen's horizontal axis, after the azimuth")
    ->capture_default_str();
  app.add_option("--zoom", o.Zoom, "magnification of the fitted frame (1e-6 to 1e6)")->capture_default_str();
  app.add_option("--size", o.Size, "picture size WxH in pixels")->capture_default_str();
  app.add_option("--step", o.Step, "sample distance along rays, mm (> 0)")->capture_default_str();
  app.add_option("--threshold", o.Threshold, "accumulated opacity at which a reference ray is opaque, (0,1]")
    ->capture_default_str();
  app.add_option("--shading", o.Shading, "on | off: Phong shading of the reference")->capture_default_str();
  app.add_option("--ambient", o.Ambient, "Phong ambient coefficient")->capture_default_str();
  app.add_option("--diffuse", o.Diffuse, "Phong diffuse coefficient")->capture_default_str();
  app.add_option("--specular", o.Specular, "Phong specular coefficient")->capture_default_str();
  app.add_option("--exponent", o.Exponent, "Phong specular exponent")->capture_default_str();
  app.add_option("--background", o.Background, "R,G,B in [0,1], behind both pictures")->capture_default_str();
  app.add_option("--threads", o.Threads, "worker threads (0: all cores)")->capture_default_str();
  app.add_option("--ref-opacity", o.RefOpacity, "reference opacity per mm, \"v:a,...\" (default: see below)");
  app.add_option("--ref-color", o.RefColor, "reference colour, \"v:r:g:b,...\" (default: see below)");
  app.add_option("--ref-materials", o.RefMaterials,
                 "reference material weight maps \"c:w:a:r:g:b,...\" (thesis 5.1.1.2), instead of --ref-opacity");
  app.add_option("--dep-opacity", o.DepOpacity, "dependent opacity per mm, \"v:a,...\" (instead of the sigmoid)");
  app.add_option("--dep-color", o.DepColor, "dependent colour, \"v:r:g:b,...\" (default: see below)");
  app.add_option("--dep-sigmoid", o.DepSigmoid, "OFFSET,SLOPE of the dependent sigmoid opacity (thesis 5.2.3)");
  app.add_option("--dep-sigmoid-max", o.DepSigmoidMax, "maximum opacity per mm of the dependent sigmoid")
    ->capture_default_str();
  app.add_option("--transform", o.Transform, "ITK transform file: reference point -> dependent point");
  if (!bench && !pick)
  {
    app.add_option("--output-reference", o.OutReference, "reference intermediate image (.png, or RGBA .nrrd/.mha)");
    app.add_option("--output-dependent", o.OutDependent, "dependent intermediate image (.png, or RGBA .nrrd/.mha)");
    app.add_option("--output-depth", o.OutDepth, "termination depth map, mm, NaN where none (.nrrd, .mha, .nii.gz)");
    app.add_option("--output-termination", o.OutTermination,
                   "termination points, 3 floats LPS mm, NaN where none (.nrrd, .mha, .nii.gz)");
  }
  app.add_option("--depth-limit", o.DepthLimit, "single-pass | two-pass (identical pictures)")->capture_default_str();
  app.add_option("--skipping", o.Skipping, "on | off: leap over transparent blocks (identical pictures)")
    ->capture_default_str();
  app.add_option("--vectorize", o.Vectorize,
                 "on | off: four samples of a ray at a time where the CPU has AVX2 (identical pictures)")
    ->capture_default_str();
  app.add_option("--scene", o.Scene, "JSON file of option names and values; the command line overrides it");
  app.add_flag("--progress", o.Progress, "report progress on stderr even when it is not a terminal");
  AddFrameOption(app, "--reference-frame", o.ReferenceFrame, "frame of a 4D reference");
  AddFrameOption(app, "--dependent-frame", o.DependentFrame, "frame of a 4D dependent (e.g. a dynamic PET)");
  app.add_option("--reference-series", o.ReferenceSeries, "DICOM series of a reference directory with several");
  app.add_option("--dependent-series", o.DependentSeries, "DICOM series of a dependent directory with several");
  app.add_option("--memory-limit", o.MemoryLimit, "largest volume read, as float (e.g. 8G, 512M)")
    ->capture_default_str();
  app.add_option("--gradient-weight", o.GradientWeight,
                 "w in [0,1]: reference' = (1-w) N(reference) + w N(|gradient|) (thesis 5.2.4; 0: off)")
    ->capture_default_str();
  app.add_option("--gradient-sigma", o.GradientSigma, "Gaussian sigma of the gradient, mm (0: central differences)")
    ->capture_default_str();
  app.add_option("--ref-window", o.RefWindow, "LOW,HIGH: window of the reference, mapped onto [0,1]");
  app.add_option("--ref-window-mode", o.RefWindowMode, "clamp | zero: values outside the window (figs 5.12/5.13)")
    ->capture_default_str();
  app.add_option("--dep-window", o.DepWindow, "LOW,HIGH: window of the dependent, mapped onto [0,1]");
  app.add_option("--dep-window-mode", o.DepWindowMode, "clamp | zero: values outside the window")
    ->capture_default_str();
  app.add_option("--clip-box", o.ClipBox, "X0,X1,Y0,Y1,Z0,Z1 (LPS mm): keep only the inside, in both volumes");
  app.add_option("--cut-box", o.CutBox, "X0,X1,Y0,Y1,Z0,Z1 (LPS mm): remove the inside, in both volumes");
  app.add_option("--clip-plane", o.ClipPlanes,
                 "x>MM, x<MM, y>MM, ... (LPS mm, or 'cursor'): keep that side; repeatable, narrows the clip box");
  app.add_option("--search-depth", o.SearchDepth,
                 "MM: composite the dependent only from the reference surface to MM mm below it");
  app.add_option("--dep-composite", o.DepComposite,
                 "over | intermix | mip | average: how the dependent image is made (also in fused mode)")
    ->capture_default_str();
  if (!bench)
  {
    app.add_option("--cursor", o.Cursor, "X,Y,Z (LPS mm): draw the 3D cursor; dashed and dimmed where hidden");
    app.add_option("--cursor-length", o.CursorLength, "half length of the cursor lines, mm (0: 8% of the picture)")
      ->capture_default_str();
  }
  if (!bench && !pick)
  {
    app.add_flag("--with-slices", o.WithSlices,
                 "put the fused axial, coronal and sagittal slices through the cursor beside the picture");
    app.add_option("--display", o.Display, "radiological | neurological: left-right of the slices")
      ->capture_default_str();
  }
}

} // namespace render_detail
} // namespace depvr
