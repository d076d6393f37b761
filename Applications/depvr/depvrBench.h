#ifndef depvrBench_h
#define depvrBench_h

#include "CLI/CLI.hpp"
#include "depvrDependentRenderingImageFilter.h"
#include "depvrVolumeIO.h"
#include <functional>
#include <string>
#include <vector>

namespace depvr
{
/** Options of `depvr bench` beyond the render options it shares with `depvr render`. */
struct BenchOptions
{
  unsigned int Frames = 36;
  std::string Json;
  bool Accuracy = false;
  std::string AccuracyCsv;
  std::string AccuracyPlot;
  std::string AccuracySize = "128x128";
  unsigned int AccuracyRepeats = 3;
  bool Vtk = false;
  std::string VtkPicture;
  double TruthMinimumStep = 1.0 / 128.0;
  bool ToleranceOnly = false; // --accuracy-tolerance-only: the tolerance rows without the big table
  double StartRssMb = 0.0;    // resident memory before the inputs are read (libraries, CLI), 0: unknown
};

void
AddBenchOptions(CLI::App & app, BenchOptions & options);
/** Checks the bench's own options and output paths; throws UserError. */
void
CheckBenchOptions(const BenchOptions & options);

/** What the render command built from the options, handed to the bench loop. */
struct BenchContext
{
  DependentRenderingImageFilter::Pointer Renderer;
  Camera::Pointer RenderCamera;
  VolumeType::Pointer Reference;
  VolumeType::Pointer Dependent;
  AffineTransformType::ConstPointer Transform;
  TransferFunction::Pointer ReferenceFunction;
  TransferFunction::Pointer DependentFunction;
  /** The picture of the mode from the two intermediate images (fusion or composite). */
  std::function<RGBImageType::Pointer(const RGBAImageType *, const RGBAImageType *)> Picture;
  unsigned int Threads;
  double ReadMilliseconds;
};

int
RunBenchLoop(BenchContext & context, const BenchOptions & options);

/** The render command with a bench hook: with bench set, it parses the bench options instead
 * of the outputs and hands the configured pipeline to RunBenchLoop. */
int
RunRenderOrBench(const std::vector<std::string> & args, BenchOptions * bench);

} // namespace depvr

#endif
