// depvr figures: regenerates the thesis' figures of the exploration issue (issue 6) from built-in
// data (the pots phantom) and Debian's mricron-data (ch2bet T1, AAL atlas -> simulated PET).
#include "depvrBitmapFont.h"
#include "depvrCLI.h"
#include "depvrCommands.h"
#include "depvrSlicePanel.h"
#include "depvrVolumeIO.h"
#include "depvrWindowLevelImageFilter.h"
#include "itkImageFileReader.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "nlohmann/json.hpp"
#include <cmath>
#include <iostream>
#include <sys/stat.h>

namespace depvr
{
namespace
{
bool
FileExists(const std::string & path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

/** Runs one depvr command line in-process; a failure ends the figures with its status. */
void
Depvr(const std::vector<std::string> & args)
{
  const int status = RunMain(args);
  if (status != kExitSuccess)
  {
    throw UserError("figures", "'depvr " + args[0] + "' failed (status " + std::to_string(status) + ")");
  }
}

PictureType::Pointer
ReadPicture(const std::string & path)
{
  auto reader = itk::ImageFileReader<PictureType>::New();
  reader->SetFileName(path);
  reader->Update();
  PictureType::Pointer p = reader->GetOutput();
  p->DisconnectPipeline();
  return p;
}

void
WritePicture(const PictureType * picture, const std::string & path)
{
  AtomicOutputs files;
  files.Write(picture, path);
  files.Commit();
}

/** A row of pictures with a caption under each. */
void
Row(const std::vector<std::pair<std::string, std::string>> & panels, const std::string & path)
{
  PictureType::Pointer row;
  for (const auto & [file, caption] : panels)
  {
    PictureType::Pointer p = ReadPicture(file);
    const auto s = p->GetBufferedRegion().GetSize();
    auto framed = PictureType::New();
    PictureType::RegionType region;
    region.SetSize({ { s[0], s[1] + 16 } });
    framed->SetRegions(region);
    framed->Allocate();
    framed->FillBuffer(itk::RGBPixel<unsigned char>(static_cast<unsigned char>(0)));
    for (unsigned int y = 0; y < s[1]; ++y)
      for (unsigned int x = 0; x < s[0]; ++x)
        framed->GetBufferPointer()[y * s[0] + x] = p->GetBufferPointer()[y * s[0] + x];
    DrawText(framed, 4, static_cast<int>(s[1]) + 3, caption, { { 255, 255, 255 } }, 2);
    row = row ? SideBySide(row, framed, 4) : framed;
  }
  WritePicture(row, path);
}

/** The window/level transfer curve out(v) of WindowLevelImageFilter, sampled by the filter
 * itself on a ramp of values, as a line plot (thesis figs. 5.12 clamp, 5.13 zero). */
void
WindowLevelPlot(WindowLevelEnums::Mode mode, const std::string & title, const std::string & path)
{
  constexpr unsigned int n = 401, width = 480, height = 320, left = 50, right = 20, top = 30, bottom = 40;
  auto ramp = VolumeType::New();
  VolumeType::RegionType region;
  region.SetSize({ { n, 1, 1 } });
  ramp->SetRegions(region);
  ramp->Allocate();
  for (unsigned int i = 0; i < n; ++i)
    ramp->GetBufferPointer()[i] = static_cast<float>(i) / (n - 1); // v from 0 to 1
  auto filter = WindowLevelImageFilter<VolumeType>::New();
  filter->SetInput(ramp);
  filter->SetLower(0.3);
  filter->SetUpper(0.7);
  filter->SetMode(mode);
  filter->Update();
  auto plot = PictureType::New();
  PictureType::RegionType pr;
  pr.SetSize({ { width, height } });
  plot->SetRegions(pr);
  plot->Allocate();
  plot->FillBuffer(itk::RGBPixel<unsigned char>(static_cast<unsigned char>(255)));
  auto set = [&](int x, int y, unsigned char r, unsigned char g, unsigned char b) {
    if (x >= 0 && y >= 0 && x < static_cast<int>(width) && y < static_cast<int>(height))
    {
      auto & p = plot->GetBufferPointer()[y * width + x];
      p[0] = r, p[1] = g, p[2] = b;
    }
  };
  const int w = width - left - right, h = height - top - bottom;
  auto px = [&](double v) { return static_cast<int>(left + v * w); };
  auto py = [&](double o) { return static_cast<int>(top + (1.0 - o) * h); };
  for (int x = 0; x <= w; ++x)
    set(left + x, top + h, 0, 0, 0);
  for (int y = 0; y <= h; ++y)
    set(left, top + y, 0, 0, 0);
  for (double v : { 0.3, 0.7 }) // the window's bounds, dotted
    for (int y = 0; y <= h; y += 3)
      set(px(v), top + y, 150, 150, 150);
  int lastY = -1;
  for (unsigned int i = 0; i < n; ++i)
  {
    const double v = static_cast<double>(i) / (n - 1);
    const int x = px(v), y = py(filter->GetOutput()->GetBufferPointer()[i]);
    const int from = lastY < 0 ? y : lastY;
    for (int yy = std::min(from, y); yy <= std::max(from, y); ++yy)
      for (int t = 0; t < 2; ++t)
        set(x, yy + t, 200, 30, 30);
    lastY = y;
  }
  DrawText(plot, left, 8, title, { { 0, 0, 0 } }, 2);
  DrawText(plot, px(0.3) - 8, top + h + 6, "0.3", { { 0, 0, 0 } }, 2);
  DrawText(plot, px(0.7) - 8, top + h + 6, "0.7", { { 0, 0, 0 } }, 2);
  DrawText(plot, left + w / 2 - 60, top + h + 22, "input value v", { { 0, 0, 0 } }, 2);
  DrawText(plot, 8, py(1.0) - 4, "1", { { 0, 0, 0 } }, 2);
  DrawText(plot, 8, py(0.0) - 4, "0", { { 0, 0, 0 } }, 2);
  WritePicture(plot, path);
}

/** Two tumour-like spheres (one deep, one under the cortex) on the MRI's grid (thesis fig. 5.7). */
void
WriteSpheres(const std::string & mriPath, const std::string & path)
{
  const VolumeType::Pointer mri = ReadVolume(mriPath);
  auto spheres = VolumeType::New();
  spheres->CopyInformation(mri);
  spheres->SetRegions(mri->GetLargestPossibleRegion());
  spheres->Allocate();
  // Centre of the brain's voxels and its extent along x.
  double c[3] = { 0, 0, 0 }, count = 0, xmax = -HUGE_VAL;
  itk::ImageRegionIteratorWithIndex<VolumeType> it(mri, mri->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() > 0)
    {
      VolumeType::PointType p;
      mri->TransformIndexToPhysicalPoint(it.GetIndex(), p);
      for (int a = 0; a < 3; ++a)
        c[a] += p[a];
      xmax = std::max(xmax, p[0]);
      ++count;
    }
  }
  for (double & x : c)
    x /= std::max(1.0, count);
  const double deep[3] = { c[0] - 15, c[1] + 5, c[2] + 10 };
  const double superficial[3] = { xmax - 22, c[1] - 20, c[2] + 25 };
  itk::ImageRegionIteratorWithIndex<VolumeType> out(spheres, spheres->GetLargestPossibleRegion());
  for (; !out.IsAtEnd(); ++out)
  {
    VolumeType::PointType p;
    spheres->TransformIndexToPhysicalPoint(out.GetIndex(), p);
    const double d1 = std::hypot(p[0] - deep[0], p[1] - deep[1], p[2] - deep[2]);
    const double d2 = std::hypot(p[0] - superficial[0], p[1] - superficial[1], p[2] - superficial[2]);
    // Smooth balls of radius 12 mm, value 1 inside.
    const double v = std::max(0.5 - 0.5 * std::tanh((d1 - 12.0) / 2.0), 0.5 - 0.5 * std::tanh((d2 - 12.0) / 2.0));
    out.Set(static_cast<float>(v));
  }
  AtomicOutputs files;
  files.Write(spheres.GetPointer(), path);
  files.Commit();
}
} // namespace

int
RunFigures(const std::vector<std::string> & args)
{
  std::string dir, templates = "/usr/share/mricron/templates";
  unsigned int size = 384, potsSize = 128;
  bool noReal = false;
  CLI::App app("Regenerate the thesis' figures: 5.3 a-d (pots), 5.7 (two spheres in the MRI), 5.12/5.13 (window/\n"
               "level curves), 5.14/5.15 (gradient weighting), 5.16/5.17 (slices and 3D with cursor), and a\n"
               "comparison row (dependent, independent, intermix, MIP) on the real pair.",
               "depvr figures");
  app.add_option("--output-dir", dir, "directory of the figures (PNG + JSON sidecars) and their data")->required();
  app.add_option("--templates", templates, "mricron-data templates (ch2bet.nii.gz, aal.nii.gz)")->capture_default_str();
  app.add_option("--size", size, "picture size in pixels (square)")->capture_default_str();
  app.add_option("--pots-size", potsSize, "voxels per axis of the pots phantom")->capture_default_str();
  app.add_flag("--no-real", noReal, "only the figures of built-in data (pots, window/level curves)");
  if (!ParseArguments(app, args))
    return kExitSuccess;
  if (size < 16 || size > 4096)
    throw UserError("--size", "must be from 16 to 4096");
  if (potsSize < 8 || potsSize > 512)
    throw UserError("--pots-size", "must be from 8 to 512");
  const std::string mri = templates + "/ch2bet.nii.gz", atlas = templates + "/aal.nii.gz";
  if (!noReal && (!FileExists(mri) || !FileExists(atlas)))
    throw UserError("--templates", "'" + templates + "' lacks ch2bet.nii.gz or aal.nii.gz (install mricron-data, or --no-real)");
  ::mkdir(dir.c_str(), 0777);
  if (!FileExists(dir))
    throw UserError("--output-dir", "cannot create '" + dir + "'");
  const std::string data = dir + "/data";
  ::mkdir(data.c_str(), 0777);
  const std::string px = std::to_string(size) + "x" + std::to_string(size);
  std::vector<std::string> written;
  auto render = [&](std::vector<std::string> a, const std::string & name) {
    a.insert(a.begin(), "render");
    a.insert(a.end(), { "-o", dir + "/" + name + ".png" });
    Depvr(a);
    written.push_back(dir + "/" + name + ".png");
  };

  // 5.3 a-d: the pots (as Data/demo.sh).
  if (!FileExists(data + "/reference.nii.gz") || !FileExists(data + "/dependent.nii.gz"))
    Depvr({ "phantom", "pots", "--output-dir", data, "--size", std::to_string(potsSize) });
  const std::vector<std::string> pots{ "--reference", data + "/reference.nii.gz", "--dependent",
                                       data + "/dependent.nii.gz", "--view", "anterior", "--elevation", "45",
                                       "--size", px, "--ref-opacity", "0.3:0,0.55:0.35,0.65:0.35,0.9:1",
                                       "--ref-color",
                                       "0.3:0.1:0.7:0.1,0.7:0.1:0.7:0.1,0.9:0.85:0.85:0.85,1:0.85:0.85:0.85",
                                       "--dep-sigmoid", "0.3,20", "--dep-sigmoid-max", "0.4", "--dep-color",
                                       "0.1:0:0:0,0.7:1:1:1" };
  auto with = [](std::vector<std::string> a, std::initializer_list<std::string> more) {
    a.insert(a.end(), more);
    return a;
  };
  render(with(pots, { "--mode", "independent" }), "fig5_3a_independent");
  render(with(pots, { "--mode", "fused" }), "fig5_3b_fused");
  render(with(pots, { "--mode", "dependent" }), "fig5_3c_dependent");
  render(with(pots, { "--fusion", "weighted", "--weights", "0.4,1.0" }), "fig5_3d_weighted");
  // The cutting cube on the pots: the front half of the left pot removed.
  render(with(pots, { "--cut-box", "-64,0,-64,0,-64,64", "--cursor", "-30,0,0" }), "explore_pots_cut_cursor");

  // 5.12 / 5.13: the window/level curves.
  WindowLevelPlot(WindowLevelEnums::Mode::Clamp, "fig 5.12: window 0.3-0.7, clamp", dir + "/fig5_12_window_clamp.png");
  WindowLevelPlot(WindowLevelEnums::Mode::ZeroOutside, "fig 5.13: window 0.3-0.7, zero outside",
                  dir + "/fig5_13_window_zero.png");
  written.push_back(dir + "/fig5_12_window_clamp.png");
  written.push_back(dir + "/fig5_13_window_zero.png");

  if (!noReal)
  {
    // The real pair, as Data/demo-real.sh.
    const std::string pet = data + "/pet.nii.gz", tfm = data + "/T.tfm";
    if (!FileExists(pet) || !FileExists(tfm))
    {
      Depvr({ "simulate-pet", "--mri", mri, "--atlas", atlas, "--seed", "1", "-o", pet, "--true-transform",
              data + "/T_true.tfm" });
      Depvr({ "register", "--fixed", mri, "--moving", pet, "-o", tfm, "--true-transform", data + "/T_true.tfm" });
    }
    const std::vector<std::string> real{ "--reference", mri, "--dependent", pet, "--transform", tfm, "--size", px,
                                         "--dep-sigmoid", "5,2", "--dep-sigmoid-max", "0.7", "--dep-color",
                                         "2:0:0:0,6.5:1:1:1" };
    // 5.7: two spheres inside the MRI, two views.
    const std::string spheres = data + "/spheres.nii.gz";
    if (!FileExists(spheres))
      WriteSpheres(mri, spheres);
    const std::vector<std::string> sph{ "--reference", mri, "--dependent", spheres, "--size", px,
                                        "--dep-opacity", "0.2:0,0.6:0.5", "--dep-color", "0:0:0:0,1:1:1:1" };
    render(with(sph, { "--view", "right" }), "fig5_7a_spheres_right");
    render(with(sph, { "--view", "superior" }), "fig5_7b_spheres_superior");
    // 5.14 / 5.15: gradient weighting (edges of the ventricles and sulci gain opacity; the near, left
    // hemisphere cut away) vs the cortex.
    render({ "--reference", mri, "--mode", "reference", "--size", px, "--view", "left", "--gradient-weight", "0.7",
             "--cut-box", "0,100,-150,150,-100,100" },
           "fig5_14_gradient_weighting_cut");
    render({ "--reference", mri, "--mode", "reference", "--size", px, "--view", "left" }, "fig5_15_cortex");
    // 5.16 / 5.17: the ortho slices and the 3D picture with the shared cursor (on the right hot spot
    // side: the slices' default window).
    Depvr({ "slices", "--reference", mri, "--dependent", pet, "--transform", tfm, "--cursor", "20,-10,15", "-o",
            dir + "/fig5_16_slices.png" });
    written.push_back(dir + "/fig5_16_slices.png");
    render(with(real, { "--view", "left", "--azimuth", "-30", "--cursor", "20,-10,15", "--clip-plane", "x<cursor",
                        "--with-slices" }),
           "fig5_17_3d_cursor_slices");
    // The comparison row on the real pair, seen from the left.
    const std::vector<std::string> left = with(real, { "--view", "left" });
    render(with(left, { "--mode", "dependent" }), "compare_dependent");
    render(with(left, { "--mode", "independent" }), "compare_independent");
    render(with(left, { "--mode", "intermix" }), "compare_intermix");
    render(with(left, { "--mode", "mip" }), "compare_mip");
    render(with(left, { "--search-depth", "8" }), "compare_fused_search_depth_8mm");
    Row({ { dir + "/compare_dependent.png", "dependent" },
          { dir + "/compare_independent.png", "independent" },
          { dir + "/compare_intermix.png", "intermix" },
          { dir + "/compare_mip.png", "mip" } },
        dir + "/compare_row.png");
    written.push_back(dir + "/compare_row.png");
  }
  for (const auto & f : written)
    std::cout << f << std::endl;
  return kExitSuccess;
}

} // namespace depvr
