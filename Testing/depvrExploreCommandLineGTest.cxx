// Issue 6 through the command line: pick, cutting and comparison options, the cursor, slices.
#include "depvrCommands.h"
#include "depvrFusionColorMap.h"
#include "depvrPictures.h"
#include "depvrTestVolumes.h"
#include "depvrVolumeIO.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "nlohmann/json.hpp"
#include "gtest/gtest.h"
#include <cmath>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <sys/stat.h>

using namespace depvr;
using Json = nlohmann::json;

namespace
{
struct Result
{
  int Status;
  std::string Out, Err;
};

Result
RunDepvr(const std::vector<std::string> & args)
{
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const int status = RunMain(args);
  std::string out = ::testing::internal::GetCapturedStdout();
  return { status, out, ::testing::internal::GetCapturedStderr() };
}

int
CountFiles(const std::string & dir)
{
  int n = 0;
  DIR * d = ::opendir(dir.c_str());
  while (dirent * e = ::readdir(d))
    n += std::string(e->d_name) != "." && std::string(e->d_name) != "..";
  ::closedir(d);
  return n;
}

std::array<unsigned long, 2>
PictureSize(const std::string & path)
{
  auto reader = itk::ImageFileReader<PictureType>::New();
  reader->SetFileName(path);
  reader->Update();
  const auto s = reader->GetOutput()->GetLargestPossibleRegion().GetSize();
  return { { s[0], s[1] } };
}

void
WriteVolume(const std::string & path, const std::function<float(const VolumeType::PointType &)> & f)
{
  // 4 x 20 x 4 mm, y from -10 to 10 (spacing 1, 0.5, 1), centred on the origin.
  auto v = depvr::testing::MakeVolume({ 5, 41, 5 }, { 1, 0.5, 1 }, f);
  AtomicOutputs files;
  files.Write(v.GetPointer(), path);
  files.Commit();
}

class ExploreCommandLine : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    char pattern[] = "/tmp/depvrExploreXXXXXX";
    s_Data = ::mkdtemp(pattern);
    WriteVolume(s_Data + "/slab.nrrd", [](const VolumeType::PointType &) { return 1.0f; });
    WriteVolume(s_Data + "/ramp.nrrd", [](const VolumeType::PointType & p) { return static_cast<float>(p[1] + 20); });
  }
  void
  SetUp() override
  {
    char pattern[] = "/tmp/depvrExploreOutXXXXXX";
    m_Out = ::mkdtemp(pattern);
  }
  std::vector<std::string>
  Command(const std::string & command, std::initializer_list<std::string> extra) const
  {
    std::vector<std::string> a{ command,         "--reference", s_Data + "/slab.nrrd", "--dependent",
                                s_Data + "/ramp.nrrd", "--view",    "anterior",            "--shading",
                                "off",           "--ref-opacity", "0:0.3,2:0.3",        "--dep-opacity",
                                "0:0,40:0.1",    "--step",      "0.25" };
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static std::string s_Data;
  std::string m_Out;
};
std::string ExploreCommandLine::s_Data;
} // namespace

// The slab with 0.3 per mm becomes opaque (0.97) at sample k, the first with
// 1 - 0.7^(step/2 + k step) >= 0.97; the dependent v = y + 20 there and along the visible samples.
TEST_F(ExploreCommandLine, PickPrintsTheAnalyticTerminationPointAndValues)
{
  const Result r = RunDepvr(Command("pick", { "--size", "3x3", "--pixel", "1,1" }));
  ASSERT_EQ(r.Status, 0) << r.Err;
  const Json j = Json::parse(r.Out);
  const double step = 0.25;
  const double depth = std::log(0.03) / std::log(0.7);
  const long k = static_cast<long>(std::ceil((depth - step / 2) / step));
  const double yt = -10.0 + k * step;
  ASSERT_TRUE(j["terminated"].get<bool>());
  EXPECT_NEAR(j["termination_point_lps_mm"][1].get<double>(), yt, 1e-9);
  EXPECT_NEAR(j["termination_point_lps_mm"][0].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["termination_depth_mm"].get<double>(), k * step, 1e-9);
  EXPECT_NEAR(j["reference"]["value"].get<double>(), 1.0, 1e-6);
  // The nearest voxel (a tie when the point lies half-way between two).
  EXPECT_LE(std::abs(j["reference"]["index"][1].get<long>() - (yt + 10) / 0.5), 0.5 + 1e-9);
  EXPECT_EQ(j["dependent"]["index"][0].get<long>(), 2);
  EXPECT_NEAR(j["dependent"]["value"].get<double>(), yt + 20.0, 1e-4);
  EXPECT_EQ(j["visible_dependent"]["samples"].get<long>(), k);
  EXPECT_NEAR(j["visible_dependent"]["maximum"].get<double>(), yt - step + 20.0, 1e-4);
  EXPECT_NEAR(j["visible_dependent"]["mean"].get<double>(), 0.5 * (-10.0 + yt - step) + 20.0, 1e-4);
  // A clip plane moves the wall: the first kept sample is at y = -5.
  const Result c = RunDepvr(Command("pick", { "--size", "3x3", "--pixel", "1,1", "--clip-plane", "y>-5.1" }));
  ASSERT_EQ(c.Status, 0) << c.Err;
  const long kc = static_cast<long>(std::ceil((depth - step) / step));
  EXPECT_NEAR(Json::parse(c.Out)["termination_point_lps_mm"][1].get<double>(), -5.0 + kc * step, 1e-9);
}

TEST_F(ExploreCommandLine, RenderRecordsCuttingCompositingAndCursorInTheSidecar)
{
  const std::string out = m_Out + "/p.png";
  const Result r = RunDepvr(Command("render", { "--size", "16x16", "-o", out, "--clip-box", "-1,1,-5,10,-2,2",
                                           "--cut-box", "0,1,0,1,0,1", "--search-depth", "3", "--dep-composite",
                                           "mip", "--cursor", "0,0,0" }));
  ASSERT_EQ(r.Status, 0) << r.Err;
  std::ifstream in(m_Out + "/p.json");
  const Json j = Json::parse(in);
  EXPECT_EQ(j["parameters"]["clip_box_lps_mm"][2].get<double>(), -5.0);
  EXPECT_EQ(j["parameters"]["cut_box_lps_mm"][1].get<double>(), 1.0);
  EXPECT_EQ(j["parameters"]["search_depth_mm"].get<double>(), 3.0);
  EXPECT_EQ(j["parameters"]["dependent_compositing"], "mip");
  EXPECT_GT(j["parameters"]["cursor"]["visible_pixels"].get<long>() + j["parameters"]["cursor"]["hidden_pixels"].get<long>(), 0);
  for (const std::string mode : { "intermix", "mip", "average" })
  {
    const Result m = RunDepvr(Command("render", { "--size", "8x8", "-o", m_Out + "/" + mode + ".png", "--mode", mode }));
    EXPECT_EQ(m.Status, 0) << m.Err;
    std::ifstream s(m_Out + "/" + mode + ".json");
    EXPECT_EQ(Json::parse(s)["parameters"]["dependent_compositing"], mode);
  }
}

TEST_F(ExploreCommandLine, BadExploreOptionsExitTwoWithOneLineAndNoFile)
{
  const std::vector<std::vector<std::string>> cases = {
    { "render", "--clip-box", "1,0,0,1,0,1" },       { "render", "--clip-box", "1,2,3" },
    { "render", "--cut-box", "a,b,c,d,e,f" },        { "render", "--clip-plane", "w>3" },
    { "render", "--clip-plane", "x>cursor" },        { "render", "--clip-plane", "x=3" },
    { "render", "--search-depth", "-1" },            { "render", "--search-depth", "nan" },
    { "render", "--dep-composite", "sum" },          { "render", "--mode", "mip", "--dep-composite", "average" },
    { "render", "--mode", "maximum" },               { "render", "--cursor", "1,2" },
    { "render", "--cursor-length", "-3" },           { "render", "--display", "upside-down" },
    { "pick", "--pixel", "3,0" },                    { "pick", "--pixel", "1.5,0" },
    { "pick", "--pixel", "-1,0" },                   { "bench", "--accuracy", "--mode", "mip" },
    { "bench", "--accuracy", "--cut-box", "0,1,0,1,0,1" },
  };
  for (const auto & c : cases)
  {
    std::vector<std::string> args = Command(c[0], { "--size", "3x3" });
    args.insert(args.end(), c.begin() + 1, c.end());
    if (c[0] == "render")
      args.insert(args.end(), { "-o", m_Out + "/bad.png" });
    const Result r = RunDepvr(args);
    EXPECT_EQ(r.Status, 2) << c[1] << " " << c[2];
    EXPECT_EQ(r.Err.rfind("depvr: error: --", 0), 0u) << r.Err;
    EXPECT_EQ(std::count(r.Err.begin(), r.Err.end(), '\n'), 1) << r.Err;
    EXPECT_TRUE(r.Out.empty());
  }
  for (const std::vector<std::string> & c : std::vector<std::vector<std::string>>{
         { "--display", "sideways" }, { "--ref-window", "3,1" }, { "--cursor", "x,y,z" }, { "--spacing", "-1" },
         { "--fusion", "weighted" } })
  {
    std::vector<std::string> args{ "slices", "-r", s_Data + "/slab.nrrd", "-d", s_Data + "/ramp.nrrd", "-o",
                                   m_Out + "/bad.png" };
    args.insert(args.end(), c.begin(), c.end());
    const Result r = RunDepvr(args);
    EXPECT_EQ(r.Status, 2) << c[0];
    EXPECT_EQ(r.Err.rfind("depvr: error: " + c[0], 0), 0u) << r.Err;
  }
  EXPECT_EQ(CountFiles(m_Out), 0);
}

TEST_F(ExploreCommandLine, SlicesWriteThePanelAndItsGeometry)
{
  const Result r = RunDepvr({ "slices", "-r", s_Data + "/slab.nrrd", "-d", s_Data + "/ramp.nrrd", "-o", m_Out + "/s.png",
                         "--cursor", "0,1,0", "--display", "neurological", "--dep-window", "10,30" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  std::ifstream in(m_Out + "/s.json");
  const Json j = Json::parse(in);
  const Json & s = j["parameters"]["slices"];
  EXPECT_EQ(s["axial"]["left_right_top_bottom"], "LRAP");
  // Finest spacing 0.5 mm: axial 4 x 20 mm -> 9 x 41 pixels, the cursor at y = 1 on row 22.
  EXPECT_EQ(s["axial"]["width"], 9);
  EXPECT_EQ(s["axial"]["height"], 41);
  EXPECT_EQ(s["axial"]["cursor_pixel"][1], 22);
  EXPECT_EQ(j["parameters"]["dep_window"][1].get<double>(), 30.0);
  const auto size = PictureSize(m_Out + "/s.png");
  EXPECT_EQ(size[1], 41u);
  EXPECT_GT(size[0], 9u + 9u + 41u);
  EXPECT_EQ(CountFiles(m_Out), 2);
}

// slices selects frames as render does: frame 1 of a 4D dependent gives the panel of a 3D file
// holding that frame, pixel for pixel.
TEST_F(ExploreCommandLine, SlicesShowTheSelectedFrameOfA4DVolume)
{
  using Volume4 = itk::Image<float, 4>;
  auto v4 = Volume4::New();
  Volume4::RegionType region;
  region.SetSize({ { 5, 41, 5, 2 } });
  v4->SetRegions(region);
  const double spacing[4] = { 1, 0.5, 1, 1 };
  v4->SetSpacing(spacing);
  const double origin[4] = { -2, -10, -2, 0 };
  v4->SetOrigin(origin);
  v4->Allocate();
  for (itk::IndexValueType z = 0; z < 5; ++z)
    for (itk::IndexValueType y = 0; y < 41; ++y)
      for (itk::IndexValueType x = 0; x < 5; ++x)
      {
        const float py = static_cast<float>(-10 + 0.5 * y);
        v4->SetPixel({ { x, y, z, 0 } }, py + 20);
        v4->SetPixel({ { x, y, z, 1 } }, 40 - (py + 20)); // the ramp reversed
      }
  auto writer = itk::ImageFileWriter<Volume4>::New();
  writer->SetInput(v4);
  writer->SetFileName(m_Out + "/dyn.nii");
  writer->Update();
  WriteVolume(m_Out + "/reversed.nrrd", [](const VolumeType::PointType & p) { return static_cast<float>(20 - p[1]); });

  const auto panel = [&](const std::string & dependent, std::initializer_list<std::string> extra) {
    std::vector<std::string> a{ "slices", "-r", s_Data + "/ramp.nrrd", "-d", dependent, "--dep-window", "0,40",
                                "-o", m_Out + "/" + std::to_string(CountFiles(m_Out)) + ".png" };
    a.insert(a.end(), extra.begin(), extra.end());
    const Result r = RunDepvr(a);
    EXPECT_EQ(r.Status, 0) << r.Err;
    auto reader = itk::ImageFileReader<PictureType>::New();
    reader->SetFileName(a[8]);
    reader->Update();
    return PictureType::Pointer(reader->GetOutput());
  };
  const auto expected = panel(m_Out + "/reversed.nrrd", {});
  const auto frame1 = panel(m_Out + "/dyn.nii", { "--dependent-frame", "1" });
  const auto frame0 = panel(m_Out + "/dyn.nii", {});
  ASSERT_EQ(expected->GetLargestPossibleRegion(), frame1->GetLargestPossibleRegion());
  const std::size_t n = expected->GetLargestPossibleRegion().GetNumberOfPixels();
  std::size_t differFromFrame0 = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    ASSERT_EQ(expected->GetBufferPointer()[i], frame1->GetBufferPointer()[i]) << i;
    differFromFrame0 += !(frame0->GetBufferPointer()[i] == frame1->GetBufferPointer()[i]);
  }
  EXPECT_GT(differFromFrame0, 100u); // frame 0 is the other ramp: the option changes the slices
  const std::size_t files = CountFiles(m_Out);
  for (const std::string bad : { "2", "-1" })
  {
    const Result r = RunDepvr({ "slices", "-r", s_Data + "/slab.nrrd", "-d", m_Out + "/dyn.nii", "--dependent-frame",
                                bad, "-o", m_Out + "/bad.png" });
    EXPECT_EQ(r.Status, 2) << bad;
    EXPECT_EQ(r.Err.rfind("depvr: error: ", 0), 0u) << r.Err;
    EXPECT_EQ(r.Err.find("18446744073709551615"), std::string::npos) << r.Err;
  }
  // info and register read frames too.
  for (const std::vector<std::string> & args :
       { std::vector<std::string>{ "info", m_Out + "/dyn.nii", "--frame", "-1" },
         std::vector<std::string>{ "register", "--fixed", m_Out + "/dyn.nii", "--moving", m_Out + "/dyn.nii",
                                   "--moving-frame", "-1", "-o", m_Out + "/never.tfm" } })
  {
    const Result r = RunDepvr(args);
    EXPECT_EQ(r.Status, 2) << args[0];
    EXPECT_NE(r.Err.find("must be a frame index"), std::string::npos) << r.Err;
  }
  EXPECT_EQ(CountFiles(m_Out), static_cast<int>(files));
}

// A 0/1 mask (all non-zero voxels 1: P1 = P10 = P50 = P99) with the default transfer function
// and window: the mask is opaque and white in 3D and bright in the slices. The ramps started at
// 1 and ended above it, so the mask was transparent and black.
TEST_F(ExploreCommandLine, DefaultsShowAMaskWhoseVoxelsAllHaveOneValue)
{
  WriteVolume(m_Out + "/mask.nrrd", [](const VolumeType::PointType & p) { return std::abs(p[1]) < 3 ? 1.0f : 0.0f; });
  const Result r = RunDepvr({ "render", "-r", m_Out + "/mask.nrrd", "--mode", "reference", "--shading", "off",
                              "--size", "9x9", "--output-reference", m_Out + "/ref.nrrd", "-o", m_Out + "/m.png" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  std::ifstream in(m_Out + "/m.json");
  const Json j = Json::parse(in);
  EXPECT_EQ(j["parameters"]["transfer_functions"]["reference_opacity"], "0:0,1:0.6");
  auto reader = itk::ImageFileReader<itk::Image<itk::RGBAPixel<float>, 2>>::New();
  reader->SetFileName(m_Out + "/ref.nrrd");
  reader->Update();
  const auto centre = reader->GetOutput()->GetPixel({ { 4, 4 } });
  // The anterior ray crosses the 5 mm of voxels at 1 (and the ramps on either side): opaque.
  EXPECT_GT(centre[3], 0.97f);
  EXPECT_NEAR(centre[0] / centre[3], 1.0f, 0.05f); // the default grey ramp puts white at 1
  const Result s = RunDepvr({ "slices", "-r", m_Out + "/mask.nrrd", "-d", m_Out + "/mask.nrrd", "-o", m_Out + "/s.png" });
  ASSERT_EQ(s.Status, 0) << s.Err;
  std::ifstream sin(m_Out + "/s.json");
  const Json k = Json::parse(sin);
  EXPECT_EQ(k["parameters"]["ref_window"][0].get<double>(), 0.0);
  EXPECT_EQ(k["parameters"]["ref_window"][1].get<double>(), 1.0);
}

// A piecewise-constant dependent (body 2000, lesion 20000: P50 = P75 = P95) in Bq/ml and in
// MBq/ml: the default sigmoid scales with the unit, so both give the same dependent image. The
// tie fell back to a slope of 1 in absolute units: MBq data became a uniform fog.
TEST_F(ExploreCommandLine, DefaultDependentSigmoidFollowsTheVolumesUnit)
{
  for (double scale : { 1.0, 1e-6 })
  {
    WriteVolume(m_Out + "/pet.nrrd", [scale](const VolumeType::PointType & p) {
      // One row of lesion in 31 non-zero rows: 3% of the voxels, so P50 = P75 = P95 = 2000.
      const double v = std::abs(p[1]) < 0.5 ? 20000.0 : (std::abs(p[1]) < 8 ? 2000.0 : 0.0);
      return static_cast<float>(scale * v);
    });
    const std::string tag = scale == 1.0 ? "bq" : "mbq";
    const Result r = RunDepvr({ "render", "-r", s_Data + "/slab.nrrd", "-d", m_Out + "/pet.nrrd", "--mode",
                                "independent", "--size", "9x9", "--view", "right", "--output-dependent",
                                m_Out + "/" + tag + ".nrrd", "-o", m_Out + "/" + tag + ".png" });
    ASSERT_EQ(r.Status, 0) << r.Err;
    std::ifstream in(m_Out + "/" + tag + ".json");
    const Json j = Json::parse(in);
    const double slope = j["parameters"]["transfer_functions"]["dependent_sigmoid"]["slope"].get<double>();
    EXPECT_NEAR(slope * scale, 4.0 / 18000.0, 1e-6 * 4.0 / 18000.0) << tag; // 4 / (P99 - P1)
  }
  auto read = [&](const std::string & tag) {
    auto reader = itk::ImageFileReader<itk::Image<itk::RGBAPixel<float>, 2>>::New();
    reader->SetFileName(m_Out + "/" + tag + ".nrrd");
    reader->Update();
    return itk::Image<itk::RGBAPixel<float>, 2>::Pointer(reader->GetOutput());
  };
  const auto bq = read("bq"), mbq = read("mbq");
  double largest = 0.0;
  for (std::size_t i = 0; i < 81; ++i)
    for (int k = 0; k < 4; ++k)
      largest = std::max(largest, static_cast<double>(std::abs(bq->GetBufferPointer()[i][k] - mbq->GetBufferPointer()[i][k])));
  EXPECT_LE(largest, 1e-3);
  EXPECT_GT(bq->GetBufferPointer()[40][3], 0.1f); // the centre ray crosses the lesion
}

TEST_F(ExploreCommandLine, RenderWithSlicesPutsThePanelBesideThePicture)
{
  const Result r = RunDepvr(Command("render", { "--size", "40x30", "-o", m_Out + "/w.png", "--with-slices" }));
  ASSERT_EQ(r.Status, 0) << r.Err;
  const Result s = RunDepvr({ "slices", "-r", s_Data + "/slab.nrrd", "-d", s_Data + "/ramp.nrrd", "-o",
                         m_Out + "/panel.png" });
  ASSERT_EQ(s.Status, 0) << s.Err;
  const auto w = PictureSize(m_Out + "/w.png");
  const auto p = PictureSize(m_Out + "/panel.png");
  EXPECT_EQ(w[0], 40u + 8u + p[0]);
  EXPECT_EQ(w[1], std::max(30ul, p[1]));
}

namespace
{
PictureType::Pointer
ReadPicture(const std::string & path)
{
  auto reader = itk::ImageFileReader<PictureType>::New();
  reader->SetFileName(path);
  reader->Update();
  return reader->GetOutput();
}
} // namespace

// slices --fusion perceptual: the slices and the colour bar in the perceptual map (the bar's rows
// are the map from d = 1 at the top to 0 at the bottom, at reference grey 1 for HSV and at the
// perceptual map's most colourful grey); the sidecar says so. The default stays HSV, its sidecar
// without the key.
TEST_F(ExploreCommandLine, SlicesDrawTheSlicesAndTheColourBarInTheChosenMap)
{
  for (const std::string fusion : { "hsv", "perceptual" })
  {
    std::vector<std::string> args{ "slices", "-r", s_Data + "/slab.nrrd", "-d", s_Data + "/ramp.nrrd", "-o",
                                   m_Out + "/" + fusion + ".png", "--saturation", "0.9" };
    if (fusion == "perceptual")
      args.insert(args.end(), { "--fusion", "perceptual" });
    const Result r = RunDepvr(args);
    ASSERT_EQ(r.Status, 0) << r.Err;
    std::ifstream in(m_Out + "/" + fusion + ".json");
    const Json j = Json::parse(in);
    EXPECT_EQ(j["parameters"].contains("fusion"), fusion == "perceptual");
    const auto map = fusion == "perceptual" ? FusionColorMapEnums::ColorMap::Perceptual
                                            : FusionColorMapEnums::ColorMap::HSV;
    // The bar starts after the three slices and their gaps of 8 pixels.
    const Json & s = j["parameters"]["slices"];
    const long x = s["axial"]["width"].get<long>() + s["coronal"]["width"].get<long>() +
                   s["sagittal"]["width"].get<long>() + 3 * 8;
    const auto panel = ReadPicture(m_Out + "/" + fusion + ".png");
    const auto size = panel->GetLargestPossibleRegion().GetSize();
    for (unsigned long y = 0; y < size[1]; ++y)
    {
      const double grey = 1.0 - static_cast<double>(y) / (size[1] - 1);
      const auto want = FusionColor(map, ColorBarReferenceGrey(map), grey, true, 0.9);
      const auto & got = panel->GetBufferPointer()[y * size[0] + x + 5];
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(got[k], ToByte(want[k])) << fusion << " row " << y;
    }
  }
  // The axial slice (9 x 41 pixels at the left) differs wherever it is not a line or a letter.
  const auto hsv = ReadPicture(m_Out + "/hsv.png"), perceptual = ReadPicture(m_Out + "/perceptual.png");
  const auto width = hsv->GetLargestPossibleRegion().GetSize(0);
  int slice = 0, differ = 0;
  for (unsigned long y = 0; y < 41; ++y)
    for (unsigned long x = 0; x < 9; ++x)
    {
      const auto & h = hsv->GetBufferPointer()[y * width + x];
      const bool annotation = h[0] == 255 && (h[1] == 255 || h[1] == 220); // white letters, yellow lines
      slice += !annotation;
      differ += !annotation && h != perceptual->GetBufferPointer()[y * width + x];
    }
  EXPECT_GT(slice, 100);
  EXPECT_EQ(differ, slice);
}

// render --with-slices: the panel follows the render's --fusion, pixel for pixel the panel of
// slices --fusion perceptual of the same volumes.
TEST_F(ExploreCommandLine, RenderWithSlicesFollowsTheRendersFusion)
{
  const Result r = RunDepvr(
    Command("render", { "--size", "40x30", "-o", m_Out + "/w.png", "--with-slices", "--fusion", "perceptual" }));
  ASSERT_EQ(r.Status, 0) << r.Err;
  const Result s = RunDepvr({ "slices", "-r", s_Data + "/slab.nrrd", "-d", s_Data + "/ramp.nrrd", "-o",
                              m_Out + "/panel.png", "--fusion", "perceptual" });
  ASSERT_EQ(s.Status, 0) << s.Err;
  const auto w = ReadPicture(m_Out + "/w.png");
  const auto p = ReadPicture(m_Out + "/panel.png");
  const auto ws = w->GetLargestPossibleRegion().GetSize();
  const auto ps = p->GetLargestPossibleRegion().GetSize();
  ASSERT_EQ(ws[0], 40u + 8u + ps[0]);
  for (unsigned long y = 0; y < ps[1]; ++y)
    for (unsigned long x = 0; x < ps[0]; ++x)
      ASSERT_EQ(w->GetBufferPointer()[y * ws[0] + 48 + x], p->GetBufferPointer()[y * ps[0] + x]) << x << " " << y;
  std::ifstream in(m_Out + "/w.json");
  EXPECT_EQ(Json::parse(in)["parameters"]["slices"]["fusion"], "perceptual");
}

TEST_F(ExploreCommandLine, FiguresOfBuiltInDataAreWrittenWithSidecars)
{
  const Result r = RunDepvr({ "figures", "--output-dir", m_Out + "/f", "--no-real", "--size", "32", "--pots-size", "16" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  for (const std::string name : { "fig5_3a_independent", "fig5_3b_fused", "fig5_3c_dependent", "fig5_3d_weighted",
                                  "explore_pots_cut_cursor" })
  {
    EXPECT_EQ(PictureSize(m_Out + "/f/" + name + ".png")[0], 32u) << name;
    std::ifstream in(m_Out + "/f/" + name + ".json");
    EXPECT_EQ(Json::parse(in)["command"], "render");
  }
  EXPECT_EQ(PictureSize(m_Out + "/f/fig5_12_window_clamp.png")[0], 480u);
  EXPECT_EQ(PictureSize(m_Out + "/f/fig5_13_window_zero.png")[0], 480u);
  EXPECT_EQ(RunDepvr({ "figures", "--output-dir", m_Out + "/g", "--templates", m_Out + "/none" }).Status, 2);
}
