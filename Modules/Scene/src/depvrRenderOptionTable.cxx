// The options of the render description, defined once (depvrRenderOptionTable.h): the command
// line's options and --help, the --scene keys and docs/cli.md come from this table.
#include "depvrRenderOptionTable.h"

#include "depvrCommandLineParsing.h"
#include <type_traits>

namespace depvr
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

using D = RenderDescription;
constexpr unsigned int kRender = static_cast<unsigned int>(RenderCommand::Render);
constexpr unsigned int kBench = static_cast<unsigned int>(RenderCommand::Bench);
constexpr unsigned int kPick = static_cast<unsigned int>(RenderCommand::Pick);
constexpr unsigned int kView = static_cast<unsigned int>(RenderCommand::View);
constexpr unsigned int kAll = kRender | kBench | kPick | kView;
constexpr bool kShow = true; // --help shows the default

RenderOption
Opt(const char * name, RenderOption::Member target, const char * unit, const char * help, unsigned int commands = kAll,
    bool showDefault = false)
{
  return RenderOption{ name, "", target, unit, help, commands, false, showDefault };
}

std::vector<RenderOption>
MakeTable()
{
  std::vector<RenderOption> t = {
    { "reference", "r", &D::Reference, "", "reference volume (NIfTI, NRRD, MetaImage)", kAll, true, false },
    { "dependent", "d", &D::Dependent, "", "dependent volume (needed except in --mode reference)", kAll, false, false },
    { "pixel", "", &D::Pixel, "pixels", "U,V: column and row of the picture (0,0 at the top left)", kPick, true, false },
    { "output", "o", &D::Output, "", "picture to write (.png; a .json sidecar goes beside it)", kRender, true, false },
    Opt("mode", &D::Mode, "",
        "fused | reference | dependent | independent | intermix | mip | average (the last three: "
        "comparison renderings of the dependent, in front of the wall)",
        kAll, kShow),
    Opt("fusion", &D::Fusion, "",
        "hsv | weighted | perceptual (fused mode; perceptual: CIELAB lightness from the reference, "
        "the dependent as hue, sRGB picture; also the slice panel's map)",
        kAll, kShow),
    Opt("saturation", &D::Saturation, "",
        "where the dependent is defined, [0,1]: HSV saturation (perceptual: fraction of the map's chroma)", kAll,
        kShow),
    Opt("weights", &D::Weights, "", "WR,WD: weights of the reference and dependent pictures (weighted fusion)", kAll,
        kShow),
    Opt("view", &D::View, "", "right | left | anterior | posterior | superior | inferior", kAll, kShow),
    Opt("azimuth", &D::Azimuth, "deg", "degrees about the superior axis, after the view", kAll, kShow),
    Opt("elevation", &D::Elevation, "deg", "degrees about the screen's horizontal axis, after the azimuth", kAll, kShow),
    Opt("zoom", &D::Zoom, "", "magnification of the fitted frame (1e-6 to 1e6)", kAll, kShow),
    Opt("pan", &D::Pan, "mm", "X,Y,Z (LPS mm): move the frame's centre by this vector (its part across the view)"),
    Opt("size", &D::Size, "pixels", "picture size WxH in pixels", kAll, kShow),
    Opt("step", &D::Step, "mm", "sample distance along rays, mm (> 0)", kAll, kShow),
    Opt("threshold", &D::Threshold, "", "accumulated opacity at which a reference ray is opaque, (0,1]", kAll, kShow),
    Opt("tolerance", &D::Tolerance, "grey levels",
        "E > 0: choose the step and opacity floors so that the picture is within E grey levels of the "
        "ground truth (RMSE <= E, 99th percentile <= 2E); an explicit --step wins (0: off)",
        kAll, kShow),
    Opt("shading", &D::Shading, "", "on | off: Phong shading of the reference", kAll, kShow),
    Opt("ambient", &D::Ambient, "", "Phong ambient coefficient", kAll, kShow),
    Opt("diffuse", &D::Diffuse, "", "Phong diffuse coefficient", kAll, kShow),
    Opt("specular", &D::Specular, "", "Phong specular coefficient", kAll, kShow),
    Opt("exponent", &D::Exponent, "", "Phong specular exponent", kAll, kShow),
    Opt("background", &D::Background, "", "R,G,B in [0,1], behind both pictures", kAll, kShow),
    Opt("threads", &D::Threads, "", "worker threads (0: all cores)", kAll, kShow),
    Opt("ref-opacity", &D::RefOpacity, "per mm", "reference opacity per mm, \"v:a,...\" (default: see below)"),
    Opt("ref-color", &D::RefColor, "", "reference colour, \"v:r:g:b,...\" (default: see below)"),
    Opt("ref-materials", &D::RefMaterials, "",
        "reference material weight maps \"c:w:a:r:g:b,...\" (thesis 5.1.1.2), instead of --ref-opacity"),
    Opt("dep-opacity", &D::DepOpacity, "per mm", "dependent opacity per mm, \"v:a,...\" (instead of the sigmoid)"),
    Opt("dep-color", &D::DepColor, "", "dependent colour, \"v:r:g:b,...\" (default: see below)"),
    Opt("dep-sigmoid", &D::DepSigmoid, "", "OFFSET,SLOPE of the dependent sigmoid opacity (thesis 5.2.3)"),
    Opt("dep-sigmoid-max", &D::DepSigmoidMax, "per mm", "maximum opacity per mm of the dependent sigmoid", kAll, kShow),
    Opt("transform", &D::Transform, "", "ITK transform file: reference point -> dependent point"),
    Opt("output-reference", &D::OutReference, "", "reference intermediate image (.png, or RGBA .nrrd/.mha)", kRender),
    Opt("output-dependent", &D::OutDependent, "", "dependent intermediate image (.png, or RGBA .nrrd/.mha)", kRender),
    Opt("output-depth", &D::OutDepth, "mm", "termination depth map, mm, NaN where none (.nrrd, .mha, .nii.gz)",
        kRender),
    Opt("output-termination", &D::OutTermination, "mm",
        "termination points, 3 floats LPS mm, NaN where none (.nrrd, .mha, .nii.gz)", kRender),
    Opt("depth-limit", &D::DepthLimit, "", "single-pass | two-pass (identical pictures)", kAll, kShow),
    Opt("skipping", &D::Skipping, "", "on | off: leap over transparent blocks (identical pictures)", kAll, kShow),
    Opt("vectorize", &D::Vectorize, "",
        "on | off: four samples of a ray at a time where the CPU has AVX2 (identical pictures)", kAll, kShow),
    Opt("scene", &D::Scene, "", "JSON file of option names and values; the command line overrides it"),
    Opt("progress", &D::Progress, "", "report progress on stderr even when it is not a terminal"),
    Opt("reference-frame", &D::ReferenceFrame, "", "frame of a 4D reference", kAll, kShow),
    Opt("dependent-frame", &D::DependentFrame, "", "frame of a 4D dependent (e.g. a dynamic PET)", kAll, kShow),
    Opt("reference-series", &D::ReferenceSeries, "", "DICOM series of a reference directory with several"),
    Opt("dependent-series", &D::DependentSeries, "", "DICOM series of a dependent directory with several"),
    Opt("memory-limit", &D::MemoryLimit, "bytes", "largest volume read, as float (e.g. 8G, 512M)", kAll, kShow),
    Opt("gradient-weight", &D::GradientWeight, "",
        "w in [0,1]: reference' = (1-w) N(reference) + w N(|gradient|) (thesis 5.2.4; 0: off)", kAll, kShow),
    Opt("gradient-sigma", &D::GradientSigma, "mm", "Gaussian sigma of the gradient, mm (0: central differences)", kAll,
        kShow),
    Opt("ref-window", &D::RefWindow, "", "LOW,HIGH: window of the reference, mapped onto [0,1]"),
    Opt("ref-window-mode", &D::RefWindowMode, "", "clamp | zero: values outside the window (figs 5.12/5.13)", kAll,
        kShow),
    Opt("dep-window", &D::DepWindow, "", "LOW,HIGH: window of the dependent, mapped onto [0,1]"),
    Opt("dep-window-mode", &D::DepWindowMode, "", "clamp | zero: values outside the window", kAll, kShow),
    Opt("clip-box", &D::ClipBox, "mm", "X0,X1,Y0,Y1,Z0,Z1 (LPS mm): keep only the inside, in both volumes"),
    Opt("cut-box", &D::CutBox, "mm", "X0,X1,Y0,Y1,Z0,Z1 (LPS mm): remove the inside, in both volumes"),
    Opt("clip-plane", &D::ClipPlanes, "mm",
        "x>MM, x<MM, y>MM, ... (LPS mm, or 'cursor'): keep that side; repeatable, narrows the clip box"),
    Opt("search-depth", &D::SearchDepth, "mm",
        "MM: composite the dependent only from the reference surface to MM mm below it"),
    Opt("dep-composite", &D::DepComposite, "",
        "over | intermix | mip | average: how the dependent image is made (also in fused mode)", kAll, kShow),
    Opt("cursor", &D::Cursor, "mm", "X,Y,Z (LPS mm): draw the 3D cursor; dashed and dimmed where hidden",
        kRender | kPick | kView),
    Opt("cursor-length", &D::CursorLength, "mm", "half length of the cursor lines, mm (0: 8% of the picture)",
        kRender | kPick | kView, kShow),
    Opt("with-slices", &D::WithSlices, "",
        "put the fused axial, coronal and sagittal slices through the cursor beside the picture", kRender),
    Opt("display", &D::Display, "", "radiological | neurological: left-right of the slices", kRender | kView, kShow),
  };
  return t;
}
} // namespace

const std::vector<RenderOption> &
RenderOptionTable()
{
  static const std::vector<RenderOption> table = MakeTable();
  return table;
}

bool
OptionBelongsTo(const RenderOption & option, RenderCommand command)
{
  return (option.Commands & static_cast<unsigned int>(command)) != 0;
}

void
AddRenderOptions(CLI::App & app, RenderDescription & description, RenderCommand command,
                 const std::function<void(CLI::App &)> & commandOptions)
{
  app.footer(kDefaultsHelp);
  for (const RenderOption & spec : RenderOptionTable())
  {
    if (OptionBelongsTo(spec, command))
    {
      const std::string name = "--" + spec.Name + (spec.ShortName.empty() ? "" : ",-" + spec.ShortName);
      CLI::Option * option = std::visit(
        [&](auto member) -> CLI::Option * {
          auto & value = description.*member;
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, bool>)
            return app.add_flag(name, value, spec.Help);
          else if constexpr (std::is_same_v<T, uint64_t>)
            return AddFrameOption(app, name, value, spec.Help); // refuses negative frames itself
          else
            return app.add_option(name, value, spec.Help);
        },
        spec.Target);
      // Which options were given (RenderDescription::Given): a value seen on the command line or
      // in the scene, whatever it is.
      if (!std::holds_alternative<bool RenderDescription::*>(spec.Target))
        option->each([&description, name = spec.Name](const std::string &) { description.Given.insert(name); });
      if (spec.Required)
        option->required();
      if (spec.ShowDefault)
        option->capture_default_str();
    }
    // The command's own options (bench's) stand where render has its output.
    if (spec.Name == "output" && commandOptions)
      commandOptions(app);
  }
}

} // namespace depvr
