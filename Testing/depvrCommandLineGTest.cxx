// The command-line contract of DESIGN.md 3, exercised in-process through RunMain.
#include "depvrCommandLineTesting.h"
#include "depvrColorMapMetrics.h"
#include "depvrCommands.h"
#include "depvrFusionColorMap.h"
#include "depvrPerceptualColorMap.h"
#include "depvrPictures.h"
#include "depvrVolumeIO.h"
#include "itkImageFileReader.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "nlohmann/json.hpp"
#include "gtest/gtest.h"
#include <dirent.h>
#include <fstream>
#include <random>
#include <sys/stat.h>
#include <unistd.h>

using namespace depvr;

namespace
{
using depvr::testing::CountFiles;
using depvr::testing::Exists;
using depvr::testing::ReadAll;
using depvr::testing::Result;
using depvr::testing::RunCommand;
using depvr::testing::TempDir;

class CommandLine : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    s_Data = TempDir();
    const Result r = RunCommand({ "phantom", "pots", "--output-dir", s_Data, "--size", "16", "--tolerance", "1e-3" });
    ASSERT_EQ(r.Status, 0) << r.Err;
  }
  void
  SetUp() override
  {
    m_Out = TempDir();
  }
  std::vector<std::string>
  Render(std::initializer_list<std::string> extra) const
  {
    std::vector<std::string> a{ "render", "--reference", s_Data + "/reference.nii.gz", "--dependent",
                                s_Data + "/dependent.nii.gz", "--size", "24x20" };
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static std::string s_Data;
  std::string m_Out;
};
std::string CommandLine::s_Data;
} // namespace

TEST_F(CommandLine, PhantomWritesBothVolumesWithHeaders)
{
  EXPECT_TRUE(Exists(s_Data + "/reference.nii.gz"));
  EXPECT_TRUE(Exists(s_Data + "/dependent.nii.gz"));
  const auto v = ReadVolume(s_Data + "/dependent.nii.gz");
  EXPECT_EQ(v->GetLargestPossibleRegion().GetSize()[2], 16u);
  EXPECT_NEAR(v->GetSpacing()[0], 8.0, 1e-6);
  EXPECT_NEAR(v->GetOrigin()[0], -60.0, 1e-4);
}

TEST_F(CommandLine, RenderWritesThePictureAndASidecarWithTheEffectiveParameters)
{
  const Result r = RunCommand(Render({ "-o", m_Out + "/p.png", "--view", "left", "--step", "1" }));
  ASSERT_EQ(r.Status, 0) << r.Err;
  ASSERT_TRUE(Exists(m_Out + "/p.png"));
  std::ifstream in(m_Out + "/p.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["parameters"]["size"][0], 24);
  EXPECT_EQ(j["parameters"]["step_mm"], 1.0);
  EXPECT_EQ(j["camera"]["view"], "left");
  EXPECT_EQ(j["camera"]["direction"][0], -1.0);
  EXPECT_TRUE(j["timings_ms"].contains("render"));
  EXPECT_TRUE(j["inputs"]["reference"].contains("spacing"));
  EXPECT_EQ(CountFiles(m_Out), 2); // no temporaries left
  // The sidecar names the version that --version prints (they once disagreed: 0.1.0 and 0.1.3).
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(RunMain({ "--version" }), 0);
  const std::string version = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ("depvr " + j["depvr_version"].get<std::string>() + "\n", version);
}

// A pair on one voxel grid with empty blocks takes the four-sample batches where the CPU has AVX2;
// --vectorize off takes the scalar loop: the same bytes in every float map, and the sidecars say
// which ran.
TEST_F(CommandLine, VectorizeOffWritesTheSameBytesAndTheSidecarSaysWhichRan)
{
  const std::string ref = s_Data + "/reference.nii.gz";
  for (const std::string v : { "on", "off" })
  {
    const std::string stem = m_Out + "/" + v;
    const Result r = RunCommand({ "render", "--reference", ref, "--dependent", ref, "--size", "40x36", "--step", "0.7",
                                  "--azimuth", "31", "--elevation", "12", "--vectorize", v, "-o", stem + ".png",
                                  // ramps high in the phantom's range [0, 0.69]: empty blocks, so the pair grid
                                  "--ref-opacity", "0.5:0,0.69:0.8", "--dep-opacity", "0.4:0,0.69:0.5",
                                  "--output-reference", stem + "_ref.nrrd", "--output-dependent", stem + "_dep.nrrd",
                                  "--output-depth", stem + "_depth.nrrd" });
    ASSERT_EQ(r.Status, 0) << r.Err;
    std::ifstream in(stem + ".json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["parameters"]["vectorize"], v);
    EXPECT_EQ(j["parameters"]["vectorized"], v == "on" && __builtin_cpu_supports("avx2"));
  }
  for (const std::string f : { "_ref.nrrd", "_dep.nrrd", "_depth.nrrd" })
  {
    EXPECT_EQ(ReadAll(m_Out + "/on" + f), ReadAll(m_Out + "/off" + f)) << f;
  }
}

TEST_F(CommandLine, EveryModeFusionAndOutputWorks)
{
  for (const std::string mode : { "fused", "reference", "dependent", "independent" })
  {
    for (const std::string fusion : { "hsv", "weighted", "perceptual" })
    {
      const std::string stem = m_Out + "/" + mode + "_" + fusion;
      auto args = Render({ "-o", stem + ".png", "--mode", mode, "--fusion", fusion, "--output-depth",
                           stem + "_depth.nrrd", "--output-termination", stem + "_term.mha", "--output-reference",
                           stem + "_ref.png", "--threads", "1" });
      if (mode != "reference") // no dependent image there (refused below)
        args.insert(args.end(), { "--output-dependent", stem + "_dep.nrrd" });
      const Result r = RunCommand(args);
      ASSERT_EQ(r.Status, 0) << mode << " " << r.Err;
      for (const std::string suffix : { ".png", ".json", "_depth.nrrd", "_term.mha", "_ref.png", "_ref.json" })
        EXPECT_TRUE(Exists(stem + suffix)) << stem + suffix;
      EXPECT_EQ(Exists(stem + "_dep.nrrd"), mode != "reference") << stem;
    }
  }
  const VolumeHeader h = ReadVolumeHeader(m_Out + "/fused_hsv_term.mha");
  EXPECT_EQ(h.Components, 3u);
  EXPECT_EQ(h.Size[0], 24u);
  EXPECT_EQ(h.Size[1], 20u);
}

TEST_F(CommandLine, SceneFileSetsOptionsAndTheCommandLineOverridesIt)
{
  std::ofstream(m_Out + "/scene.json") << R"({"size": "30x10", "mode": "reference", "step": 2,
      "ref-opacity": "0:0,1:0.5", "azimuth": 15})";
  const Result r = RunCommand({ "render", "--reference", s_Data + "/reference.nii.gz", "--scene", m_Out + "/scene.json",
                         "--size", "12x8", "-o", m_Out + "/s.png" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  std::ifstream in(m_Out + "/s.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["parameters"]["size"][0], 12);
  EXPECT_EQ(j["parameters"]["mode"], "reference");
  EXPECT_EQ(j["parameters"]["step_mm"], 2.0);
  EXPECT_EQ(j["camera"]["azimuth_deg"], 15.0);
  EXPECT_EQ(j["parameters"]["transfer_functions"]["reference_opacity"], "0:0,1:0.5");
}

// --clip-plane may be repeated: a scene's list is one plane per element, as on the command line.
TEST_F(CommandLine, SceneListOfClipPlanesNarrowsTheClipBoxByEachPlane)
{
  std::ofstream(m_Out + "/planes.json") << R"({"size": "12x8", "mode": "reference",
      "clip-plane": ["x>-5", "y<7.5", "z>2"]})";
  const Result r = RunCommand(
    { "render", "--reference", s_Data + "/reference.nii.gz", "--scene", m_Out + "/planes.json", "-o", m_Out + "/p.png" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  std::ifstream in(m_Out + "/p.json");
  const auto box = nlohmann::json::parse(in)["parameters"]["clip_box_lps_mm"];
  ASSERT_TRUE(box.is_array()) << box;
  ASSERT_EQ(box.size(), 6u);
  EXPECT_EQ(box[0], -5.0);
  EXPECT_EQ(box[3], 7.5);
  EXPECT_EQ(box[4], 2.0);
  EXPECT_TRUE(box[1].is_null()) << box;

  // Flags: true gives the flag, false leaves it out (CLI11 flags take no value).
  for (const char * flag : { "true", "false" })
  {
    std::ofstream(m_Out + "/flag.json") << R"({"size": "12x8", "mode": "reference", "progress": )" << flag << "}";
    const Result f = RunCommand(
      { "render", "--reference", s_Data + "/reference.nii.gz", "--scene", m_Out + "/flag.json", "-o", m_Out + "/f.png" });
    EXPECT_EQ(f.Status, 0) << flag << ": " << f.Err;
    EXPECT_EQ(f.Err.find("rendering 100%") != std::string::npos, std::string(flag) == "true") << f.Err;
  }

  std::ofstream(m_Out + "/badplane.json") << R"({"clip-plane": ["x>1", "w<2"]})";
  const Result bad = RunCommand(
    { "render", "--reference", s_Data + "/reference.nii.gz", "--scene", m_Out + "/badplane.json", "-o", m_Out + "/q.png" });
  EXPECT_EQ(bad.Status, 2);
  EXPECT_NE(bad.Err.find("'w<2'"), std::string::npos) << bad.Err;
  EXPECT_FALSE(std::ifstream(m_Out + "/q.png").good());
}

TEST_F(CommandLine, HelpListsOptionsAndExitsZero)
{
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(RunMain({ "render", "--help" }), 0);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("--dep-sigmoid"), std::string::npos);
  EXPECT_NE(out.find("P75"), std::string::npos); // the data-derived defaults are documented
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(RunMain({ "--help" }), 0);
  EXPECT_NE(::testing::internal::GetCapturedStdout().find("render"), std::string::npos);
}

// Each user error: exit 2, one line starting "depvr: error:", and no file left behind.
TEST_F(CommandLine, UserErrorsExitTwoWithOneErrorLineAndNoFile)
{
  const std::string o = m_Out + "/never.png";
  std::ofstream(m_Out + "/garbage.nii.gz") << "garbage, not gzip";
  std::ofstream(m_Out + "/bad.json") << "{ \"size\": ";
  std::ofstream(m_Out + "/unknown.json") << R"({"colour-scheme": "x"})";
  std::ofstream(m_Out + "/bad.tfm") << "#Insight Transform File V1.0\nnonsense\n";
  // Volumes that cannot be registered (beside the outputs, so they count as inputs).
  const std::string inputs = TempDir();
  auto writeNrrd = [&](const std::string & name, unsigned nz, float inside, float outside) {
    std::ofstream f(inputs + "/" + name, std::ios::binary);
    f << "NRRD0004\ntype: float\ndimension: 3\nsizes: 8 8 " << nz << "\nspacings: 2 2 2\nencoding: raw\nendian: little\n\n";
    for (unsigned i = 0; i < 64 * nz; ++i)
    {
      const float v = i % 64 == 27 ? inside : outside;
      f.write(reinterpret_cast<const char *>(&v), sizeof v);
    }
  };
  writeNrrd("two_slices.nrrd", 2, 5.0f, 1.0f); // "less than 4 pixels along dimension 2" from ITK
  writeNrrd("six_slices.nrrd", 6, 5.0f, 1.0f); // 6 / shrink 4 = one voxel: "A spacing of 0" from ITK
  writeNrrd("constant.nrrd", 8, 100.0f, 100.0f); // "A spacing of 0 is not allowed" from ITK
  writeNrrd("spot.nrrd", 8, 100.0f, 0.0f);
  const std::vector<std::vector<std::string>> cases = {
    { "register", "--fixed", inputs + "/two_slices.nrrd", "--moving", inputs + "/spot.nrrd", "-o", m_Out + "/t.tfm" },
    { "register", "--fixed", inputs + "/constant.nrrd", "--moving", inputs + "/spot.nrrd", "-o", m_Out + "/t.tfm" },
    { "register", "--fixed", inputs + "/six_slices.nrrd", "--moving", inputs + "/spot.nrrd", "-o", m_Out + "/t.tfm" },
    { "render", "-o", o },
    Render({ "-o", o, "--mode", "sideways" }),
    Render({ "-o", o, "--fusion", "average" }),
    Render({ "-o", o, "--vectorize", "maybe" }),
    Render({ "-o", o, "--step", "0" }),
    Render({ "-o", o, "--step", "-1" }),
    Render({ "-o", o, "--step", "abc" }),
    Render({ "-o", o, "--threshold", "0" }),
    Render({ "-o", o, "--threshold", "1.5" }),
    Render({ "-o", o, "--size", "0x10" }),
    Render({ "-o", o, "--size", "big" }),
    Render({ "-o", o, "--view", "front" }),
    Render({ "-o", o, "--background", "1,2" }),
    Render({ "-o", o, "--weights", "1,-1" }),
    Render({ "-o", o, "--saturation", "2" }),
    Render({ "-o", o, "--zoom", "0" }),
    Render({ "-o", o, "--zoom", "1e200" }), // was an internal error (ITK: singular matrix)
    Render({ "-o", o, "--saturation", "" }), // "" read as 0: a grey picture
    Render({ "-o", o, "--azimuth=" }),
    Render({ "-o", o, "--transform", "" }), // "" read as no transform
    Render({ "-o", o, "--output-depth", "" }),
    Render({ "-o", o, "--output-reference", m_Out + "/r.nii.gz" }), // RGBA float has no NIfTI type
    Render({ "-o", o, "--output-dependent", m_Out + "/d.NII" }),
    Render({ "-o", o, "--mode", "reference", "--output-dependent", m_Out + "/d.png" }), // was written blank
    Render({ "-o", o, "--output-depth", m_Out + "/d.mhd" }), // its .zraw stayed behind
    Render({ "-o", o, "--cursor", "1e30,0,0" }),
    Render({ "-o", o, "--clip-plane", "x>0x10" }), // hexadecimal
    Render({ "-o", o, "--threads", "100000" }), // ITK lowered it silently, the sidecar said 100000
    { "register", "--fixed", s_Data + "/reference.nii.gz", "--moving", s_Data + "/dependent.nii.gz", "-o",
      m_Out + "/t.tfm", "--threads", "100000" },
    { "phantom", "pots", "--output-dir", m_Out, "--threads", "100000" },
    Render({ "-o", o, "--ref-materials", "0.5:0.2:0.1:1:1:1", "--ref-color", "0:0:0:0,1:1:1:1" }),
    { "bench", "--reference", s_Data + "/reference.nii.gz", "--dependent", s_Data + "/dependent.nii.gz",
      "--truth-min-step", "0" },
    { "bench", "--reference", s_Data + "/reference.nii.gz", "--dependent", s_Data + "/dependent.nii.gz",
      "--accuracy-repeats", "0" },
    { "bench", "--reference", s_Data + "/reference.nii.gz", "--dependent", s_Data + "/dependent.nii.gz",
      "--vtk-picture", m_Out + "/v.png" },
    {},
    Render({ "-o", o, "--shading", "maybe" }),
    Render({ "-o", o, "--ref-opacity", "0:0,1" }),
    Render({ "-o", o, "--dep-color", "0:0:0:7" }),
    Render({ "-o", o, "--dep-sigmoid", "1" }),
    Render({ "-o", m_Out + "/never.jpg" }),
    Render({ "-o", m_Out + "/no/such/dir/x.png" }),
    Render({ "-o", o, "--output-depth", m_Out + "/depth.png" }),
    Render({ "-o", o, "--scene", m_Out + "/bad.json" }),
    Render({ "-o", o, "--scene", m_Out + "/unknown.json" }),
    Render({ "-o", o, "--transform", m_Out + "/bad.tfm" }),
    Render({ "-o", o, "--transform", m_Out + "/missing.tfm" }),
    Render({ "-o", o, "--unknown-option", "3" }),
    Render({ "-o", s_Data + "/reference.nii.gz" }),
    { "render", "--reference", m_Out + "/garbage.nii.gz", "--mode", "reference", "-o", o },
    { "render", "--reference", m_Out, "--mode", "reference", "-o", o },
    { "render", "--reference", s_Data + "/reference.nii.gz", "-o", o }, // fused needs a dependent
    { "info", m_Out + "/missing.nii" },
    { "info" },
    { "phantom", "teapot", "--output-dir", m_Out + "/t" },
    { "phantom", "pots", "--output-dir", m_Out + "/p", "--size", "2" },
    { "frobnicate" },
    { "bench", "--reference", s_Data + "/reference.nii.gz", "--dependent", s_Data + "/dependent.nii.gz", "--frames",
      "0" },
    { "bench", "--reference", s_Data + "/reference.nii.gz", "--dependent", s_Data + "/dependent.nii.gz",
      "--accuracy-size", "0x5" },
    { "bench", "--reference", s_Data + "/reference.nii.gz", "--dependent", s_Data + "/dependent.nii.gz", "--json",
      m_Out + "/no/such/dir/b.json" },
    { "bench", "--reference", m_Out + "/garbage.nii.gz", "--mode", "reference" },
    { "register", "--fixed", m_Out + "/missing.nii", "--moving", s_Data + "/dependent.nii.gz", "-o",
      m_Out + "/t.tfm" },
    { "register", "--fixed", s_Data + "/reference.nii.gz", "--moving", m_Out + "/garbage.nii.gz", "-o",
      m_Out + "/t.tfm" },
  };
  for (const auto & args : cases)
  {
    std::string joined;
    for (const auto & a : args)
      joined += a + " ";
    const int before = CountFiles(m_Out);
    const Result r = RunCommand(args);
    EXPECT_EQ(r.Status, 2) << joined << "\n" << r.Err;
    EXPECT_EQ(r.Err.rfind("depvr: error: ", 0), 0u) << joined << "\n" << r.Err;
    EXPECT_EQ(std::count(r.Err.begin(), r.Err.end(), '\n'), 1) << joined << "\n" << r.Err;
    EXPECT_EQ(r.Err.find("(0x"), std::string::npos) << joined << "\n" << r.Err; // no ITK object address
    EXPECT_EQ(CountFiles(m_Out), before) << joined;
    EXPECT_FALSE(Exists(o));
  }
  // The register refusals say what is wrong with the input (ITK's messages spoke of overlap and
  // of a zero spacing).
  EXPECT_NE(RunCommand(cases[0]).Err.find("needs at least 8 along each axis"), std::string::npos);
  EXPECT_NE(RunCommand(cases[1]).Err.find("is constant"), std::string::npos);
  EXPECT_NE(RunCommand(cases[2]).Err.find("with --shrink up to 4 needs at least 8"), std::string::npos);
}

// No command writes over a file it reads, writes one file twice, or leaves files behind because a
// later output (a sidecar) is a directory; also when paths are spelled through "./".
TEST_F(CommandLine, OutputsOnAnInputOnEachOtherOrOnADirectoryAreRefusedBeforeAnythingIsWritten)
{
  const std::string ref = m_Out + "/ref.nii.gz", dep = m_Out + "/dep.nii.gz", tfm = m_Out + "/true.tfm";
  std::ofstream(ref, std::ios::binary) << ReadAll(s_Data + "/reference.nii.gz");
  std::ofstream(dep, std::ios::binary) << ReadAll(s_Data + "/dependent.nii.gz");
  std::ofstream(tfm) << "#Insight Transform File V1.0\n#Transform 0\nTransform: AffineTransform_double_3_3\n"
                        "Parameters: 1 0 0 0 1 0 0 0 1 0 0 0\nFixedParameters: 0 0 0\n";
  ::mkdir((m_Out + "/e.json").c_str(), 0777);
  ::mkdir((m_Out + "/T.json").c_str(), 0777);
  ::mkdir((m_Out + "/ph").c_str(), 0777);
  ::mkdir((m_Out + "/ph/phantom.json").c_str(), 0777);
  const std::string refBytes = ReadAll(ref), depBytes = ReadAll(dep), tfmBytes = ReadAll(tfm);
  const std::vector<std::vector<std::string>> cases = {
    { "bench", "--reference", ref, "--dependent", dep, "--size", "8x8", "--frames", "1", "--json", ref },
    { "bench", "--reference", ref, "--dependent", dep, "--size", "8x8", "--frames", "1", "--json", m_Out + "/./dep.nii.gz" },
    { "register", "--fixed", ref, "--moving", dep, "-o", m_Out + "/t.tfm", "--resampled", dep },
    { "register", "--fixed", ref, "--moving", dep, "-o", m_Out + "/t.tfm", "--resampled", m_Out + "//ref.nii.gz" },
    { "register", "--fixed", ref, "--moving", dep, "-o", tfm, "--true-transform", tfm },
    { "register", "--fixed", ref, "--moving", dep, "-o", m_Out + "/T.tfm" },
    { "render", "--reference", ref, "--dependent", dep, "--size", "8x8", "-o", m_Out + "/a.png", "--output-depth",
      m_Out + "/x.nrrd", "--output-termination", m_Out + "/./x.nrrd" },
    { "render", "--reference", ref, "--dependent", dep, "--size", "8x8", "-o", m_Out + "/a.png", "--output-reference",
      m_Out + "/y.png", "--output-dependent", m_Out + "/../" + m_Out.substr(m_Out.find_last_of('/') + 1) + "/y.png" },
    { "render", "--reference", ref, "--dependent", dep, "--size", "8x8", "-o", m_Out + "/e.png", "--output-depth",
      m_Out + "/d.nrrd" },
    { "phantom", "pots", "--output-dir", m_Out + "/ph", "--size", "16" },
    { "simulate-pet", "--mri", ref, "--atlas", dep, "-o", m_Out + "/./ref.nii.gz", "--true-transform", m_Out + "/st.tfm" },
    { "simulate-pet", "--mri", ref, "--atlas", dep, "-o", m_Out + "/pet.nii.gz", "--true-transform", ref },
  };
  for (const auto & args : cases)
  {
    std::string joined;
    for (const auto & a : args)
      joined += a + " ";
    const int before = CountFiles(m_Out), beforePhantom = CountFiles(m_Out + "/ph");
    const Result r = RunCommand(args);
    EXPECT_EQ(r.Status, 2) << joined << "\n" << r.Err;
    EXPECT_EQ(r.Err.rfind("depvr: error: ", 0), 0u) << joined << "\n" << r.Err;
    EXPECT_EQ(std::count(r.Err.begin(), r.Err.end(), '\n'), 1) << joined << "\n" << r.Err;
    EXPECT_EQ(CountFiles(m_Out), before) << joined;
    EXPECT_EQ(CountFiles(m_Out + "/ph"), beforePhantom) << joined;
    EXPECT_EQ(ReadAll(ref), refBytes) << joined;
    EXPECT_EQ(ReadAll(dep), depBytes) << joined;
    EXPECT_EQ(ReadAll(tfm), tfmBytes) << joined;
  }
}

TEST_F(CommandLine, InfoPrintsGeometryAndValueRange)
{
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(RunMain({ "info", s_Data + "/dependent.nii.gz" }), 0);
  const std::string text = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(text.find("-0.0"), std::string::npos) << text; // NIfTI's negated axes printed -0.0
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["size"][0], 16);
  EXPECT_EQ(j["frames"], 1);
  EXPECT_EQ(j["orientation"], "LPS");
  EXPECT_EQ(j["pixel_type"], "float");
  EXPECT_EQ(j["value_range"][1], 1.0);
}

TEST_F(CommandLine, InfoReportsTheBackgroundTheDefaultsLeaveOut)
{
  // Noise of 0.5 about 0 everywhere around a cube of 10: a PET as scanners write it.
  auto v = VolumeType::New();
  VolumeType::RegionType region;
  region.SetSize({ { 32, 32, 32 } });
  v->SetRegions(region);
  v->Allocate();
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (itk::ImageRegionIteratorWithIndex<VolumeType> it(v, region); !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    const bool inside = i[0] >= 10 && i[0] < 22 && i[1] >= 10 && i[1] < 22 && i[2] >= 10 && i[2] < 22;
    it.Set(static_cast<float>((inside ? 10.0 : 0.0) + noise(rng)));
  }
  AtomicOutputs files;
  files.Write(v.GetPointer(), m_Out + "/noisy.nrrd");
  files.Commit();
  const Result noisy = RunCommand({ "info", m_Out + "/noisy.nrrd" });
  ASSERT_EQ(noisy.Status, 0) << noisy.Err;
  const auto b = nlohmann::json::parse(noisy.Out)["background"];
  EXPECT_TRUE(b["noisy"].get<bool>());
  EXPECT_NEAR(b["level"].get<double>(), 0.0, 0.15);
  EXPECT_NEAR(b["noise"].get<double>(), 0.5, 0.06);
  EXPECT_NEAR(b["threshold"].get<double>(), b["level"].get<double>() + 5.0 * b["noise"].get<double>(), 1e-9);
  // The phantom's dependent is exactly 0 outside: no noisy background.
  const Result exact = RunCommand({ "info", s_Data + "/dependent.nii.gz" });
  ASSERT_EQ(exact.Status, 0) << exact.Err;
  EXPECT_FALSE(nlohmann::json::parse(exact.Out)["background"]["noisy"].get<bool>());
}

TEST_F(CommandLine, BenchReportsTheTurntableAsJson)
{
  const Result r = RunCommand({ "bench", "--reference", s_Data + "/reference.nii.gz", "--dependent",
                                  s_Data + "/dependent.nii.gz", "--size", "16x12", "--frames", "5", "--json",
                                  m_Out + "/bench.json", "--step", "2" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  std::ifstream in(m_Out + "/bench.json");
  const auto j = nlohmann::json::parse(in);
  for (const char * key : { "median_ms", "min_ms", "max_ms", "frames", "threads", "samples", "peak_rss_mb" })
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["frames"], 5);
  EXPECT_LE(j["min_ms"].get<double>(), j["median_ms"].get<double>());
  EXPECT_LE(j["median_ms"].get<double>(), j["max_ms"].get<double>());
  EXPECT_GT(j["samples"].get<double>(), 0.0);
  // The peak above the resident memory at start (the libraries' pages): what grows with the inputs.
  EXPECT_GT(j["peak_rss_baseline_mb"].get<double>(), 0.0);
  EXPECT_NEAR(j["peak_rss_added_mb"].get<double>(),
              j["peak_rss_mb"].get<double>() - j["peak_rss_baseline_mb"].get<double>(), 1e-9);
}

// The accuracy table: every configuration against the ground truth; skipping on and off give
// the same pictures, hence the same errors; errors shrink with the step.
TEST_F(CommandLine, BenchAccuracyTableRowsAgreeWithAndWithoutSkipping)
{
  const Result r = RunCommand({ "bench", "--reference", s_Data + "/reference.nii.gz", "--dependent",
                                  s_Data + "/dependent.nii.gz", "--size", "16x16", "--frames", "1", "--accuracy",
                                  "--accuracy-size", "10x10", "--accuracy-repeats", "1", "--truth-min-step", "0.06",
                                  "--json", m_Out + "/acc.json", "--accuracy-csv", m_Out + "/acc.csv" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  std::ifstream in(m_Out + "/acc.json");
  const auto rows = nlohmann::json::parse(in)["accuracy"]["rows"];
  ASSERT_EQ(rows.size(), 30u); // 5 steps x 3 thresholds x skipping on/off
  for (std::size_t i = 0; i + 1 < rows.size(); i += 2)
  {
    EXPECT_EQ(rows[i]["skipping"], true);
    EXPECT_EQ(rows[i + 1]["skipping"], false);
    EXPECT_EQ(rows[i]["fused_rmse"], rows[i + 1]["fused_rmse"]);
  }
  // Step 2 mm (rows 0..5) against 0.125 mm (rows 24..29), same threshold.
  EXPECT_GT(rows[0]["reference_rmse"].get<double>(), rows[24]["reference_rmse"].get<double>());
  EXPECT_TRUE(Exists(m_Out + "/acc.csv"));
}

// --fusion perceptual: each pixel of the picture is the perceptual map of the intermediate images
// (r = luminance of the reference over the background, d = luminance of the dependent, defined
// where its opacity > 0), rounded to 8 bits; also in bench's turntable.
TEST_F(CommandLine, PerceptualFusionPictureIsTheMapOfTheIntermediateImages)
{
  const std::string stem = m_Out + "/p";
  const Result r = RunCommand(Render({ "-o", stem + ".png", "--fusion", "perceptual", "--saturation", "0.8",
                                       "--background", "0.1,0.2,0.3", "--output-reference", stem + "_ref.nrrd",
                                       "--output-dependent", stem + "_dep.nrrd" }));
  ASSERT_EQ(r.Status, 0) << r.Err;
  auto readRGBA = [](const std::string & path) {
    auto reader = itk::ImageFileReader<RGBAImageType>::New();
    reader->SetFileName(path);
    reader->Update();
    return RGBAImageType::Pointer(reader->GetOutput());
  };
  auto reader = itk::ImageFileReader<PictureType>::New();
  reader->SetFileName(stem + ".png");
  reader->Update();
  const PictureType * picture = reader->GetOutput();
  const auto ref = readRGBA(stem + "_ref.nrrd");
  const auto dep = readRGBA(stem + "_dep.nrrd");
  const double background[3] = { 0.1, 0.2, 0.3 };
  int coloured = 0, grey = 0;
  for (std::size_t i = 0; i < 24 * 20; ++i)
  {
    const auto & a = ref->GetBufferPointer()[i];
    const auto & b = dep->GetBufferPointer()[i];
    const double t = 1.0 - a[3];
    const double rGrey = Luminance(a[0] + t * background[0], a[1] + t * background[1], a[2] + t * background[2]);
    const bool defined = b[3] > 0.0f;
    const auto want = PerceptualFusionColor(rGrey, Luminance(b[0], b[1], b[2]), defined, 0.8);
    const auto & got = picture->GetBufferPointer()[i];
    for (int k = 0; k < 3; ++k)
    {
      // The intermediate images are floats; the filter computes from the same floats, so the bytes
      // agree unless a value lies within float rounding of a rounding boundary.
      EXPECT_NEAR(got[k], ToByte(want[k]), 1) << i << " " << k;
    }
    (defined && !(got[0] == got[1] && got[1] == got[2]) ? coloured : grey) += 1;
  }
  EXPECT_GT(coloured, 10);
  EXPECT_GT(grey, 10);
  std::ifstream in(stem + ".json");
  EXPECT_EQ(nlohmann::json::parse(in)["parameters"]["fusion"], "perceptual");
  const Result b = RunCommand({ "bench", "--reference", s_Data + "/reference.nii.gz", "--dependent",
                                s_Data + "/dependent.nii.gz", "--size", "16x16", "--frames", "2", "--fusion",
                                "perceptual" });
  EXPECT_EQ(b.Status, 0) << b.Err;
}

// depvr colormap-metrics prints both maps' figures in one run: the table, and the same as JSON,
// equal to the library's measurement; the perceptual map meets the issue's bounds, HSV does not.
TEST_F(CommandLine, ColorMapMetricsReportsBothMapsAndTheBounds)
{
  const Result t = RunCommand({ "colormap-metrics" });
  ASSERT_EQ(t.Status, 0) << t.Err;
  EXPECT_NE(t.Out.find("hsv"), std::string::npos);
  EXPECT_NE(t.Out.find("perceptual"), std::string::npos);
  EXPECT_NE(t.Out.find("L* leak"), std::string::npos);
  EXPECT_NE(t.Out.find("deuteranopia"), std::string::npos);
  const Result r = RunCommand({ "colormap-metrics", "--json" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  const auto j = nlohmann::json::parse(r.Out);
  EXPECT_EQ(j["grid"]["points_per_axis"], 101);
  const auto & p = j["maps"]["perceptual"];
  const auto & h = j["maps"]["hsv"];
  EXPECT_EQ(p["meets_bounds"], true);
  EXPECT_EQ(h["meets_bounds"], false);
  EXPECT_LE(p["lightness_leak"].get<double>(), j["bounds"]["lightness_leak"].get<double>());
  EXPECT_LE(p["dependent_step_cv"].get<double>(), 0.15);
  EXPECT_LE(p["reference_step_cv"].get<double>(), 0.15);
  EXPECT_LE(p["max_clip_in_8bit_steps"].get<double>(), 1.0);
  const ColorMapMetrics m = MeasureFusionColorMap(
    [](double x, double y, bool defined) { return PerceptualFusionColor(x, y, defined, 1.0); });
  EXPECT_DOUBLE_EQ(p["dependent_step_cv"].get<double>(), m.DependentStepCV);
  EXPECT_DOUBLE_EQ(p["deuteranopia_endpoints_min_de00"].get<double>(), m.DeuteranopiaEndpoints);
  EXPECT_GT(h["lightness_leak"].get<double>(), 60.0);
  const Result bad = RunCommand({ "colormap-metrics", "--saturation", "1.5" });
  EXPECT_EQ(bad.Status, 2);
  EXPECT_EQ(bad.Err.rfind("depvr: error: --saturation", 0), 0u) << bad.Err;
}

// Precedence (docs/accuracy.md): an explicit --step, on the command line or in a scene, wins over
// --tolerance, which is then not applied at all: the picture is the same bytes as without it, the
// model's floors kept; an explicit --threshold is kept either way. Without --step, --tolerance
// chooses (another step than the explicit one here, so the equality is not trivial).
TEST_F(CommandLine, ExplicitStepWinsOverToleranceBitForBit)
{
  const Result plain = RunCommand(Render({ "-o", m_Out + "/a.png", "--step", "0.7", "--threshold", "0.99" }));
  ASSERT_EQ(plain.Status, 0) << plain.Err;
  const Result given =
    RunCommand(Render({ "-o", m_Out + "/b.png", "--step", "0.7", "--threshold", "0.99", "--tolerance", "1" }));
  ASSERT_EQ(given.Status, 0) << given.Err;
  EXPECT_NE(given.Err.find("is not applied"), std::string::npos) << given.Err;
  EXPECT_EQ(ReadAll(m_Out + "/a.png"), ReadAll(m_Out + "/b.png"));
  std::ofstream(m_Out + "/scene.json") << R"({"step": 0.7, "threshold": 0.99, "tolerance": 1})";
  const Result scene = RunCommand(Render({ "-o", m_Out + "/c.png", "--scene", m_Out + "/scene.json" }));
  ASSERT_EQ(scene.Status, 0) << scene.Err;
  EXPECT_EQ(ReadAll(m_Out + "/a.png"), ReadAll(m_Out + "/c.png"));
  for (const char * name : { "/b.json", "/c.json" })
  {
    std::ifstream in(m_Out + name);
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["parameters"]["step_mm"], 0.7) << name;
    EXPECT_EQ(j["parameters"]["threshold"], 0.99) << name;
    EXPECT_EQ(j["parameters"]["tolerance"]["applied"], false) << name;
    EXPECT_EQ(j["parameters"]["tolerance"]["reference_opacity_floor_per_mm"], 1e-7) << name;
  }
  const Result chosen = RunCommand(Render({ "-o", m_Out + "/d.png", "--threshold", "0.99", "--tolerance", "1" }));
  ASSERT_EQ(chosen.Status, 0) << chosen.Err;
  std::ifstream in(m_Out + "/d.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_NE(j["parameters"]["step_mm"], 0.7);
  EXPECT_EQ(j["parameters"]["threshold"], 0.99);
  EXPECT_TRUE(j["parameters"]["tolerance"].contains("search"));
  EXPECT_NE(ReadAll(m_Out + "/a.png"), ReadAll(m_Out + "/d.png"));
}
