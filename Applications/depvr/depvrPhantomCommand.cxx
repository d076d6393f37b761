#include "depvrCLI.h"
#include "depvrCommands.h"
#include "depvrPotsPhantom.h"
#include "depvrVolumeIO.h"
#include "itkMultiThreaderBase.h"
#include "nlohmann/json.hpp"
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <sys/stat.h>

namespace depvr
{
int
RunPhantom(const std::vector<std::string> & args)
{
  std::string kind;
  std::string directory;
  unsigned int size = 128;
  double tolerance = 1e-5;
  unsigned int threads = 0;
  CLI::App app("Write a built-in test pair.", "depvr phantom");
  app.add_option("kind", kind, "pots: the thesis' pots with heat sources (section 5.1.1.2)")->required();
  app.add_option("--output-dir,-o", directory, "directory for reference.nii.gz and dependent.nii.gz")->required();
  app.add_option("--size", size, "voxels per axis of the 128 mm cube (e.g. 128 or 256)")->capture_default_str();
  app.add_option("--tolerance", tolerance, "relative residual at which the heat solver stops")
    ->capture_default_str();
  app.add_option("--threads", threads, "worker threads (0: all cores)")->capture_default_str();
  if (!ParseArguments(app, args))
  {
    return kExitSuccess;
  }
  if (kind != "pots")
  {
    throw UserError("phantom", "unknown phantom '" + kind + "' (expected pots)");
  }
  if (size < 8 || size > 1024)
  {
    throw UserError("--size", "must be from 8 to 1024");
  }
  if (!(tolerance > 0.0 && tolerance < 1.0))
  {
    throw UserError("--tolerance", "must be in (0, 1)");
  }
  struct stat st;
  if (::stat(directory.c_str(), &st) != 0)
  {
    if (::mkdir(directory.c_str(), 0777) != 0)
    {
      throw UserError("--output-dir", "'" + directory + "' cannot be created (" + std::strerror(errno) + ")");
    }
  }
  else if (!S_ISDIR(st.st_mode))
  {
    throw UserError("--output-dir", "'" + directory + "' is not a directory");
  }
  const std::string reference = directory + "/reference.nii.gz";
  const std::string dependent = directory + "/dependent.nii.gz";
  CheckOutputPath(reference, "--output-dir", false, true);
  CheckDistinctOutputs({ { "--output-dir", reference }, { "--output-dir", dependent },
                         { "--output-dir", directory + "/phantom.json" } },
                       {});
  CheckThreadCount(threads);
  if (threads > 0)
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
  }

  const auto start = std::chrono::steady_clock::now();
  auto phantom = PotsPhantom::New();
  phantom->SetSize(size);
  phantom->SetTolerance(tolerance);
  phantom->Generate();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json info;
  info["phantom"] = "pots";
  info["size"] = size;
  info["spacing_mm"] = PotsPhantom::kExtentMm / size;
  info["solver"] = { { "method", "red-black SOR, coarse to fine" },
                     { "tolerance", tolerance },
                     { "relative_residual", phantom->GetFinalResidual() },
                     { "iterations_per_level", phantom->GetIterations() },
                     { "minimum_conductivity", PotsPhantom::kMinimumConductivity } };
  info["milliseconds"] = ms;
  info["reference"] = reference;
  info["dependent"] = dependent;

  AtomicOutputs files;
  files.Write(phantom->GetReference(), reference);
  files.Write(phantom->GetDependent(), dependent);
  files.WriteText(info.dump(2) + "\n", directory + "/phantom.json");
  files.Commit();
  std::cerr << "depvr: pots phantom " << size << "^3, heat solved to relative residual "
            << phantom->GetFinalResidual() << " in " << static_cast<int>(ms) << " ms" << std::endl;
  return kExitSuccess;
}

} // namespace depvr
