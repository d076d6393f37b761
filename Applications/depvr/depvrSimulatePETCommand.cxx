// depvr simulate-pet: a simulated FDG-PET from a T1 MRI and the AAL atlas (SimulatedPET).
#include "depvrCLI.h"
#include "depvrCommands.h"
#include "depvrITKErrorText.h"
#include "depvrSimulatedPET.h"
#include "depvrVolumeIO.h"
#include "itkAffineTransform.h"
#include "nlohmann/json.hpp"
#include <algorithm>
#include <iostream>
#include <sstream>

namespace depvr
{
int
RunSimulatePET(const std::vector<std::string> & args)
{
  std::string mriPath, atlasPath, output, truePath, side = "left", rotation = "3,-4,5", translation = "6,-5,4";
  std::string memory = "8G", noiseModel = "counts", orientation = "LPS", units = "uptake";
  double fwhm = 6.0, voxel = 2.0, noise = 0.08, factor = 0.55, backgroundNoise = 0.3, oblique = 0.0, axialFov = 0.0;
  unsigned int seed = 1;
  std::string frameDuration;
  int frames = 0;                   // issue 19: 0 = a static 3D PET
  std::vector<std::string> spheres; // issue 25: per-subject hypometabolism patterns
  CLI::App app("Build a simulated FDG-PET from a brain-extracted T1 MRI and the AAL atlas on the same grid\n"
               "(Debian's mricron-data: /usr/share/mricron/templates/ch2bet.nii.gz and aal.nii.gz): grey matter\n"
               "high, white matter low, one temporal lobe hypometabolic, a deep and a superficial hot spot, blurred,\n"
               "on a coarser grid, misaligned by a known rigid transform, with noise.",
               "depvr simulate-pet");
  app.add_option("--mri", mriPath, "brain-extracted T1 MRI (zero outside the brain)")->required();
  app.add_option("--atlas", atlasPath, "AAL atlas on the MRI's grid (labels 1-116, aal.nii.txt numbering)")->required();
  app.add_option("--output,-o", output, "PET volume to write (.nii.gz, .nii, .nrrd, .mha)")->required();
  app.add_option("--true-transform", truePath,
                 "ITK transform file of the misalignment, MRI point -> PET point (the convention of depvr register)")
    ->required();
  app.add_option("--seed", seed, "seed of the noise")->capture_default_str();
  app.add_option("--fwhm", fwhm, "scanner resolution, FWHM in mm")->capture_default_str();
  app.add_option("--voxel-size", voxel, "PET voxel size, mm")->capture_default_str();
  app.add_option("--noise", noise, "relative noise at grey-matter uptake (0: none)")->capture_default_str();
  app.add_option("--hypometabolism-side", side, "left | right: side of the temporal hypometabolism")
    ->capture_default_str();
  app.add_option("--hypometabolism-factor", factor, "grey-matter uptake factor of that temporal lobe, [0,1]")
    ->capture_default_str();
  app.add_option("--rotation", rotation, "misalignment RX,RY,RZ in degrees about the brain's centre")
    ->capture_default_str();
  app.add_option("--translation", translation, "misalignment TX,TY,TZ in mm (LPS)")->capture_default_str();
  app.add_option("--noise-model", noiseModel,
                 "counts | scanner: noise only where there is uptake, clipped at 0 (counts), or over the whole "
                 "field of view with negative values, as a reconstructed PET (scanner)")
    ->capture_default_str();
  app.add_option("--background-noise", backgroundNoise,
                 "scanner model: standard deviation of the noise outside the head, uptake units")
    ->capture_default_str();
  app.add_option("--orientation", orientation,
                 "the PET grid's axes as LPS letters (LPS: identity, RAS: x and y flipped, RSA, ...)")
    ->capture_default_str();
  app.add_option("--oblique", oblique, "tilt of the PET grid about its first axis, degrees (gantry tilt)")
    ->capture_default_str();
  app.add_option("--axial-fov", axialFov, "extent of the field of view along the superior axis, mm (0: whole head)")
    ->capture_default_str();
  app.add_option("--units", units, "uptake | bqml | suv: grey matter 10, 10000 Bq/ml or SUV 8")
    ->capture_default_str();
  app.add_option("--hypometabolism", spheres,
                 "X,Y,Z,R,F: grey-matter uptake times F within R mm of (X,Y,Z) (LPS mm, MRI space); repeatable")
    ->expected(1)
    ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  auto * framesOption = app.add_option("--frames", frames,
                 "dynamic PET: N consecutive frames from injection, written as one 4D NIfTI (pixdim[4] the frame "
                 "duration) and a .json sidecar of the frame times; FDG-like kinetics (docs/real-data.md)");
  app.add_option("--frame-duration", frameDuration,
                 "seconds of each frame: one value for all, or a list S1,S2,... (its length gives N without "
                 "--frames; default 300)");
  app.add_option("--memory-limit", memory, "largest volume read, as float (e.g. 8G, 512M)")->capture_default_str();
  if (!ParseArguments(app, args))
  {
    return kExitSuccess;
  }
  if (side != "left" && side != "right")
    throw UserError("--hypometabolism-side", "'" + side + "' (expected left or right)");
  if (!(factor >= 0.0 && factor <= 1.0))
    throw UserError("--hypometabolism-factor", "must be in [0, 1]");
  if (!(fwhm >= 0.0) || !std::isfinite(fwhm) || fwhm > 50.0)
    throw UserError("--fwhm", "must be from 0 to 50 mm");
  if (!(voxel >= 0.25) || !std::isfinite(voxel) || voxel > 20.0)
    throw UserError("--voxel-size", "must be from 0.25 to 20 mm");
  if (!(noise >= 0.0) || !std::isfinite(noise) || noise > 1.0)
    throw UserError("--noise", "must be in [0, 1]");
  if (noiseModel != "counts" && noiseModel != "scanner")
    throw UserError("--noise-model", "'" + noiseModel + "' (expected counts or scanner)");
  if (!(backgroundNoise >= 0.0) || !std::isfinite(backgroundNoise) || backgroundNoise > 100.0)
    throw UserError("--background-noise", "must be from 0 to 100 uptake units");
  if (!(std::abs(oblique) <= 45.0))
    throw UserError("--oblique", "must be within +-45 degrees");
  if (!(axialFov >= 0.0) || !std::isfinite(axialFov) || (axialFov > 0.0 && axialFov < 20.0))
    throw UserError("--axial-fov", "must be 0 (whole head) or at least 20 mm");
  if (units != "uptake" && units != "bqml" && units != "suv")
    throw UserError("--units", "'" + units + "' (expected uptake, bqml or suv)");
  std::vector<double> durations;
  if (framesOption->count() > 0 || !frameDuration.empty())
  {
    if (framesOption->count() > 0 && (frames < 1 || frames > 1000))
      throw UserError("--frames", "must be from 1 to 1000");
    if (frameDuration.empty())
      frameDuration = "300";
    durations = ParseNumberList(frameDuration, std::count(frameDuration.begin(), frameDuration.end(), ',') + 1,
                                "--frame-duration");
    if (frames == 0 && durations.size() > 1000)
      throw UserError("--frame-duration", "at most 1000 frames");
    if (frames > 0 && durations.size() == 1)
      durations.assign(static_cast<std::size_t>(frames), durations[0]);
    if (frames > 0 && durations.size() != static_cast<std::size_t>(frames))
      throw UserError("--frame-duration", "lists " + std::to_string(durations.size()) + " durations for --frames " +
                                              std::to_string(frames));
    for (double d : durations)
      if (!(d > 0.0) || !std::isfinite(d) || d > 86400.0)
        throw UserError("--frame-duration", "durations must be finite, positive seconds (at most 86400)");
    if (!IsNiftiPath(output))
      throw UserError("--output", "'" + output + "': dynamic frames are written as NIfTI (.nii or .nii.gz)");
  }
  const auto r = ParseNumberList(rotation, 3, "--rotation");
  const auto t = ParseNumberList(translation, 3, "--translation");
  for (double x : r)
    if (std::abs(x) > 45.0)
      throw UserError("--rotation", "angles must be within +-45 degrees");
  for (double x : t)
    if (std::abs(x) > 500.0)
      throw UserError("--translation", "shifts must be within +-500 mm");
  std::vector<SimulatedPET::HypometabolicSphere> hypometabolic;
  for (const auto & text : spheres)
  {
    const auto v = ParseNumberList(text, 5, "--hypometabolism");
    SimulatedPET::HypometabolicSphere sphere;
    for (int a = 0; a < 3; ++a)
    {
      if (std::abs(v[a]) > 500.0)
        throw UserError("--hypometabolism", "'" + text + "': the centre must be within +-500 mm");
      sphere.CentreMm[a] = v[a];
    }
    sphere.RadiusMm = v[3];
    sphere.Fraction = v[4];
    if (!(sphere.RadiusMm > 0.0 && sphere.RadiusMm <= 200.0))
      throw UserError("--hypometabolism", "'" + text + "': the radius must be in (0, 200] mm");
    if (!(sphere.Fraction >= 0.0 && sphere.Fraction <= 1.0))
      throw UserError("--hypometabolism", "'" + text + "': the fraction must be in [0, 1]");
    hypometabolic.push_back(sphere);
  }
  CheckOutputPath(output, "--output", false, true);
  CheckTransformOutputPath(truePath, "--true-transform");
  std::string sidecar;
  if (!durations.empty())
  {
    const auto slash = output.find_last_of('/');
    std::string stem = output;
    for (const char * ext : { ".nii.gz", ".NII.GZ", ".nii", ".NII" })
    {
      const std::string e = ext;
      if (stem.size() > e.size() && stem.compare(stem.size() - e.size(), e.size(), e) == 0 &&
          (slash == std::string::npos || stem.size() - e.size() > slash + 1))
      {
        stem.resize(stem.size() - e.size());
        break;
      }
    }
    sidecar = stem + ".json";
  }
  std::vector<NamedOutput> outputs{ { "--output", output }, { "--true-transform", truePath } };
  if (!sidecar.empty())
    outputs.push_back({ "--output sidecar", sidecar });
  CheckDistinctOutputs(outputs, { mriPath, atlasPath });

  ReadOptions read;
  read.MemoryLimitBytes = ParseMemorySize(memory, "--memory-limit");
  const auto mri = ReadVolume(mriPath, read);
  const auto atlas = ReadVolume(atlasPath, read);
  auto simulation = SimulatedPET::New();
  simulation->SetMRI(mri);
  simulation->SetAtlas(atlas);
  simulation->SetSeed(seed);
  simulation->SetFWHMMm(fwhm);
  simulation->SetVoxelSizeMm(voxel);
  simulation->SetNoiseLevel(noise);
  simulation->SetScannerNoise(noiseModel == "scanner");
  simulation->SetBackgroundNoise(backgroundNoise);
  try
  {
    simulation->SetOrientation(orientation);
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError("--orientation", ITKErrorText(e));
  }
  simulation->SetObliqueDegrees(oblique);
  simulation->SetAxialFieldOfViewMm(axialFov);
  simulation->SetUnitScale(units == "bqml" ? SimulatedPET::kBecquerelPerUptake
                                           : (units == "suv" ? SimulatedPET::kSUVPerUptake : 1.0));
  simulation->SetHypometabolismFactor(factor);
  simulation->SetHypometabolismSide(side == "left" ? SimulatedPETEnums::Side::Left : SimulatedPETEnums::Side::Right);
  for (const auto & sphere : hypometabolic)
    simulation->AddHypometabolicSphere(sphere);
  simulation->SetFrameDurations(durations);
  simulation->SetRotationDegrees({ { r[0], r[1], r[2] } });
  simulation->SetTranslationMm({ { t[0], t[1], t[2] } });
  try
  {
    simulation->Generate();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError(atlasPath, ITKErrorText(e));
  }
  const auto * truth = simulation->GetTrueTransform();
  auto affine = itk::AffineTransform<double, 3>::New();
  affine->SetCenter(truth->GetCenter());
  affine->SetMatrix(truth->GetMatrix());
  affine->SetTranslation(truth->GetTranslation());
  const auto & pet = simulation->GetPET();
  const auto size = pet->GetLargestPossibleRegion().GetSize();
  std::cerr << "simulate-pet: " << size[0] << "x" << size[1] << "x" << size[2] << " voxels of " << voxel
            << " mm; deep hot spot at (" << simulation->GetDeepHotSpot()[0] << ", "
            << simulation->GetDeepHotSpot()[1] << ", " << simulation->GetDeepHotSpot()[2]
            << ") mm, superficial at (" << simulation->GetSuperficialHotSpot()[0] << ", "
            << simulation->GetSuperficialHotSpot()[1] << ", " << simulation->GetSuperficialHotSpot()[2]
            << ") mm (MRI space, LPS)" << std::endl;
  AtomicOutputs files;
  if (durations.empty())
    files.Write(pet, output);
  else
  {
    // The frame times: in the BIDS PET sidecar's terms, and as mid-times in the NIfTI descrip.
    nlohmann::json j;
    j["depvr_version"] = DEPVR_VERSION;
    j["command"] = "simulate-pet";
    j["FrameTimesStart"] = nlohmann::json::array();
    j["FrameDuration"] = nlohmann::json::array();
    j["FrameMidTimes"] = nlohmann::json::array();
    std::ostringstream description;
    description << "depvr dynamic PET, frame mid-times (s):";
    for (std::size_t k = 0; k < durations.size(); ++k)
    {
      j["FrameTimesStart"].push_back(simulation->FrameStart(k));
      j["FrameDuration"].push_back(durations[k]);
      j["FrameMidTimes"].push_back(simulation->FrameMidTime(k));
      description << (k ? "," : " ") << simulation->FrameMidTime(k);
    }
    j["TimeZero"] = "injection";
    j["Units"] = units == "bqml" ? "Bq/mL" : (units == "suv" ? "SUV" : "uptake units");
    j["kinetic_model"] = {
      { "equation", "frame(t) = S * U(t) + Vb * M * Cb(t), t the frame's mid-time" },
      { "U", "(1 - exp(-t/Tt)) / (1 - exp(-Ts/Tt))" },
      { "Cb", "Bp * exp(-t/Tb) + Bt" },
      { "Tt_s", SimulatedPET::kTrappingTimeS },
      { "Ts_s", SimulatedPET::kStaticTimeS },
      { "Vb", SimulatedPET::kBloodVolume },
      { "Bp", SimulatedPET::kBloodPeak },
      { "Tb_s", SimulatedPET::kBloodClearanceS },
      { "Bt", SimulatedPET::kBloodTail },
      { "noise_reference_duration_s", SimulatedPET::kStaticDurationS },
    };
    const bool equal = std::all_of(durations.begin(), durations.end(), [&](double d) { return d == durations[0]; });
    j["pixdim4"] = equal ? "the frame duration" : "the first frame's duration (frames differ: see FrameDuration)";
    files.WriteFrames(simulation->GetFrames(), durations[0], description.str(), output);
    files.WriteText(j.dump(2) + "\n", sidecar);
    std::cerr << "simulate-pet: " << durations.size() << " frames, " << simulation->FrameStart(durations.size())
              << " s from injection; frame times in " << sidecar << std::endl;
  }
  files.WriteTransform(affine, truePath);
  files.Commit();
  return kExitSuccess;
}

} // namespace depvr
