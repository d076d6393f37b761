#include "depvrCLI.h"

#include "depvrCommands.h"
#include "depvrITKErrorText.h"
#include "depvrError.h"
#include "itkMacro.h"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace depvr
{
namespace
{
const char * kUsage = R"(depvr - dependent rendering of two registered volumes

usage: depvr <command> [options]

commands:
  render    render a reference and a dependent volume into a fused picture
  phantom   write a built-in test pair (phantom pots: the thesis' pots)
  info      print a volume's geometry and value range as JSON
  bench     time a turntable of renders; --accuracy: time against error
  register  rigidly register a moving volume (PET) to a fixed one (MRI): an ITK transform file
  simulate-pet  build a simulated FDG-PET from an MRI and the AAL atlas, misaligned by a known transform
  pick      print as JSON what the ray of one pixel meets (termination point, voxels, values)
  slices    fused axial, coronal and sagittal slices through a cursor (the 2D viewer)
  figures   regenerate the thesis' figures (pots, spheres, window/level, slices, comparisons)
  colormap-metrics  measure the fusion colour maps (hsv, perceptual): lightness leak, uniformity, colour blindness
  cohort    run a study's subjects through the Snakemake workflow (laptop, N cores or Slurm); simulate a cohort
  view      the interactive viewer: 3D view and fused slices with a linked cursor (depvr-view, Qt 5)

'depvr <command> --help' lists the options of a command with their defaults.
)";

std::string
FirstLine(std::string s)
{
  const auto nl = s.find('\n');
  if (nl != std::string::npos)
  {
    s = s.substr(0, nl);
  }
  return s;
}

int
Fail(int status, const std::string & message)
{
  std::cerr << "depvr: error: " << FirstLine(message) << std::endl;
  return status;
}
} // namespace

int
RunMain(const std::vector<std::string> & args)
{
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help")
  {
    if (args.empty())
    {
      // Bad usage: the one error line on stderr, the usage on stdout as for --help.
      std::cout << kUsage;
      return Fail(kExitUsage, "no command given (depvr --help lists them)");
    }
    std::cout << kUsage;
    return kExitSuccess;
  }
  if (args[0] == "--version")
  {
    std::cout << "depvr " DEPVR_VERSION << std::endl;
    return kExitSuccess;
  }
  const std::string command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try
  {
    if (command == "render")
    {
      return RunRender(rest);
    }
    if (command == "phantom")
    {
      return RunPhantom(rest);
    }
    if (command == "info")
    {
      return RunInfo(rest);
    }
    if (command == "bench")
    {
      return RunBench(rest);
    }
    if (command == "register")
    {
      return RunRegister(rest);
    }
    if (command == "simulate-pet")
    {
      return RunSimulatePET(rest);
    }
    if (command == "pick")
    {
      return RunPick(rest);
    }
    if (command == "slices")
    {
      return RunSlices(rest);
    }
    if (command == "figures")
    {
      return RunFigures(rest);
    }
    if (command == "colormap-metrics")
    {
      return RunColorMapMetrics(rest);
    }
    if (command == "cohort")
    {
      return RunCohort(rest);
    }
    if (command == "view")
    {
      return RunView(rest);
    }
    return Fail(kExitUsage, "unknown command '" + command + "': expected render, phantom, info, bench, register, simulate-pet, pick, slices, figures, colormap-metrics, cohort or view (see depvr --help)");
  }
  catch (const CLI::CallForHelp &)
  {
    return kExitSuccess; // the command printed its help
  }
  catch (const CLI::ParseError & e)
  {
    return Fail(kExitUsage, std::string(e.get_name() == "RequiredError" ? "missing option" : "options") + ": " +
                              e.what());
  }
  catch (const UserError & e)
  {
    return Fail(kExitUsage, e.what());
  }
  catch (const itk::ExceptionObject & e)
  {
    return Fail(kExitInternalError, "internal: " + ITKErrorText(e));
  }
  catch (const std::bad_alloc &)
  {
    return Fail(kExitInternalError, "internal: out of memory");
  }
  catch (const std::exception & e)
  {
    return Fail(kExitInternalError, std::string("internal: ") + e.what());
  }
}

} // namespace depvr
