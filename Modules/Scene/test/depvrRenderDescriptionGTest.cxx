// The render description without the command line: its validation (the command line's errors,
// word for word), its defaults from the data, its scene round trip and in-memory volumes.
#include "depvrCommandLineTesting.h"
#include "depvrError.h"
#include "depvrRenderOptionTable.h"
#include "depvrRenderScene.h"
#include "depvrSceneFile.h"
#include "depvrTestVolumes.h"
#include "gtest/gtest.h"
#include <cstring>
#include <random>
#include <functional>
#include <set>

using namespace depvr;
using depvr::testing::RunCommand;
using depvr::testing::TempDir;

namespace
{
/** A sphere of radius 6 mm (value 5) in a 24^3 volume of 1 mm voxels, 0 elsewhere: a 0/5 mask. */
VolumeType::Pointer
Sphere(double cx)
{
  return depvr::testing::MakeVolume({ 24, 24, 24 }, { 1.0, 1.0, 1.0 }, [cx](const VolumeType::PointType & p) {
    const double dx = p[0] - cx, dy = p[1], dz = p[2];
    return dx * dx + dy * dy + dz * dz <= 36.0 ? 5.0f : 0.0f;
  });
}

class RenderDescriptionTest : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    s_Dir = TempDir();
    s_ReferenceImage = Sphere(0.0);
    s_DependentImage = Sphere(2.0);
    AtomicOutputs files;
    files.Write(s_ReferenceImage.GetPointer(), s_Dir + "/reference.nrrd");
    files.Write(s_DependentImage.GetPointer(), s_Dir + "/dependent.nrrd");
    files.Commit();
  }

  /** A small render of the two spheres, one thread. */
  static RenderDescription
  Small()
  {
    RenderDescription d;
    d.Reference = s_Dir + "/reference.nrrd";
    d.Dependent = s_Dir + "/dependent.nrrd";
    d.Output = s_Dir + "/out.png";
    d.Size = "40x32";
    d.Threads = 1;
    return d;
  }

  static std::vector<unsigned char>
  Bytes(const PictureType * p)
  {
    const auto n = p->GetBufferedRegion().GetNumberOfPixels() * 3;
    const auto * b = reinterpret_cast<const unsigned char *>(p->GetBufferPointer());
    return { b, b + n };
  }

  static std::string s_Dir;
  static VolumeType::Pointer s_ReferenceImage, s_DependentImage;
};
std::string RenderDescriptionTest::s_Dir;
VolumeType::Pointer RenderDescriptionTest::s_ReferenceImage, RenderDescriptionTest::s_DependentImage;
} // namespace

TEST_F(RenderDescriptionTest, ValidationErrorsAreTheCommandLinesWordForWord)
{
  struct Case
  {
    std::function<void(RenderDescription &)> Set;
    std::vector<std::string> Args;
  };
  const std::vector<Case> cases = {
    { [](RenderDescription & d) { d.Fusion = "perceptually"; }, { "--fusion", "perceptually" } },
    { [](RenderDescription & d) { d.Mode = "x-ray"; }, { "--mode", "x-ray" } },
    { [](RenderDescription & d) { d.Size = "0x5"; }, { "--size", "0x5" } },
    { [](RenderDescription & d) { d.Step = 0.0; }, { "--step", "0" } },
    { [](RenderDescription & d) { d.Threshold = 1.5; }, { "--threshold", "1.5" } },
    { [](RenderDescription & d) { d.Tolerance = -1.0; }, { "--tolerance", "-1" } },
    { [](RenderDescription & d) {
       d.Mode = "mip";
       d.DepComposite = "average";
     },
      { "--mode", "mip", "--dep-composite", "average" } },
    { [](RenderDescription & d) { d.ClipBox = "1,0,0,1,0,1"; }, { "--clip-box", "1,0,0,1,0,1" } },
    { [](RenderDescription & d) { d.Cursor = "1,2"; }, { "--cursor", "1,2" } },
    { [](RenderDescription & d) { d.Pan = "1,2"; }, { "--pan", "1,2" } },
    { [](RenderDescription & d) { d.Pan = "0,2e6,0"; }, { "--pan", "0,2e6,0" } },
    { [](RenderDescription & d) { d.View = "top"; }, { "--view", "top" } },
    { [](RenderDescription & d) { d.ClipPlanes = { "w>3" }; }, { "--clip-plane", "w>3" } },
    { [](RenderDescription & d) { d.DepSigmoid = "1"; }, { "--dep-sigmoid", "1" } },
    { [](RenderDescription & d) { d.Output = s_Dir + "/reference.nrrd"; }, { "-o", s_Dir + "/reference.nrrd" } },
  };
  for (const Case & c : cases)
  {
    RenderDescription d = Small();
    c.Set(d);
    std::string message;
    try
    {
      RenderPlan plan;
      ValidateRenderDescription(d, RenderCommand::Render, plan);
    }
    catch (const UserError & e)
    {
      message = e.what();
    }
    ASSERT_FALSE(message.empty()) << c.Args[0] << " was accepted";
    std::vector<std::string> args = { "render", "--reference", d.Reference, "--dependent", d.Dependent };
    args.insert(args.end(), c.Args.begin(), c.Args.end());
    if (c.Args[0] != "--size")
      args.insert(args.end(), { "--size", d.Size });
    if (c.Args[0] != "-o")
      args.insert(args.end(), { "-o", d.Output });
    const auto cli = RunCommand(args);
    EXPECT_EQ(cli.Status, 2);
    EXPECT_EQ(cli.Err, "depvr: error: " + message + "\n");
  }
}

TEST_F(RenderDescriptionTest, DefaultTransferFunctionsOfAMaskFollowTheDocumentedRule)
{
  // A 0/5 mask: every percentile of the non-zero voxels is 5, so each default ramp runs from 0 to
  // 5 (docs/conventions.md) and the sigmoid's spread falls back to |offset|: slope 4/5.
  RenderDescription d = Small();
  const RenderPlan plan = PrepareRender(d, RenderCommand::Render);
  const auto & tf = plan.TransferFunctionJson;
  EXPECT_EQ(tf["reference_opacity"], "0:0,5:0.6");
  EXPECT_EQ(tf["reference_color"], "0:0.3:0.3:0.3,5:1:1:1");
  EXPECT_EQ(tf["dependent_color"], "0:0:0:0,5:1:1:1");
  EXPECT_DOUBLE_EQ(tf["dependent_sigmoid"]["offset"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(tf["dependent_sigmoid"]["slope"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(tf["dependent_sigmoid"]["maximum"].get<double>(), kDepSigmoidMaxDefault);
}

TEST_F(RenderDescriptionTest, SceneRoundTripGivesTheSameRender)
{
  RenderDescription d = Small();
  d.View = "left";
  d.Azimuth = 12.5;
  d.Elevation = -7.25;
  d.Zoom = 1.3;
  d.Step = 0.7;
  d.Shading = "off";
  d.DepSigmoid = "2,3";
  d.DepSigmoidMax = 0.45;
  d.ClipPlanes = { "x>-3", "z<4.5" };
  d.Cursor = "1,0.5,-2";
  d.DependentFrame = 0;
  const nlohmann::json scene = ToSceneJson(d, RenderCommand::Render);
  EXPECT_EQ(scene["view"], "left");
  EXPECT_EQ(scene["clip-plane"], nlohmann::json::array({ "x>-3", "z<4.5" }));
  EXPECT_FALSE(scene.contains("mode")); // defaults are left out
  // Through text, as a scene file holds it.
  const RenderDescription back = DescriptionFromScene(nlohmann::json::parse(scene.dump()), RenderCommand::Render);
  EXPECT_EQ(ToSceneJson(back, RenderCommand::Render), scene);
  EXPECT_EQ(back.Azimuth, d.Azimuth);
  EXPECT_EQ(back.Step, d.Step);

  RenderPlan a = PrepareRender(d, RenderCommand::Render);
  RenderPlan b = PrepareRender(back, RenderCommand::Render);
  const RenderResult ra = RunPreparedRender(d, a);
  const RenderResult rb = RunPreparedRender(back, b);
  EXPECT_EQ(Bytes(ra.Picture), Bytes(rb.Picture));
  EXPECT_TRUE(depvr::testing::SameBits(ra.Reference.GetPointer(), rb.Reference.GetPointer()));
  EXPECT_EQ(ra.Sidecar["parameters"], rb.Sidecar["parameters"]);
}

TEST_F(RenderDescriptionTest, VolumesInMemoryRenderAsTheirFiles)
{
  RenderDescription files = Small();
  RenderDescription memory = Small();
  memory.Reference.clear();
  memory.Dependent.clear();
  memory.ReferenceImage = s_ReferenceImage;
  memory.DependentImage = s_DependentImage;
  RenderPlan a = PrepareRender(files, RenderCommand::Render);
  RenderPlan b = PrepareRender(memory, RenderCommand::Render);
  EXPECT_EQ(Bytes(RunPreparedRender(files, a).Picture), Bytes(RunPreparedRender(memory, b).Picture));
}

TEST_F(RenderDescriptionTest, TheTableNamesEachOptionOnceWithHelp)
{
  std::set<std::string> names;
  for (const RenderOption & o : RenderOptionTable())
  {
    EXPECT_TRUE(names.insert(o.Name).second) << o.Name;
    EXPECT_FALSE(o.Help.empty()) << o.Name;
    EXPECT_NE(o.Commands, 0u) << o.Name;
  }
  // Every option of the table reaches the command line of each command it belongs to.
  for (RenderCommand command : { RenderCommand::Render, RenderCommand::Bench, RenderCommand::Pick })
  {
    RenderDescription d;
    CLI::App app;
    AddRenderOptions(app, d, command);
    for (const RenderOption & o : RenderOptionTable())
      EXPECT_EQ(app.get_option_no_throw("--" + o.Name) != nullptr, OptionBelongsTo(o, command)) << o.Name;
  }
}

TEST_F(RenderDescriptionTest, NoisyBackgroundIsEmptyWithTheDefaultTransferFunctions)
{
  // A PET-like dependent: noise of 0.3 everywhere around a sphere of 10. The defaults find the
  // background and make it exactly transparent: the rays that meet only noise keep the black
  // background, and most blocks are empty for skipping.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  auto pet = depvr::testing::MakeVolume({ 24, 24, 24 }, { 1.0, 1.0, 1.0 }, [&](const VolumeType::PointType & p) {
    const bool hot = p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= 36.0;
    return static_cast<float>((hot ? 10.0 : 0.0) + noise(rng));
  });
  RenderDescription d = Small();
  d.Dependent.clear();
  d.DependentImage = pet;
  d.Mode = "dependent";
  RenderPlan plan = PrepareRender(d, RenderCommand::Render);
  EXPECT_TRUE(plan.TransferFunctionJson["dependent_background"]["noisy"].get<bool>());
  EXPECT_TRUE(plan.TransferFunctionJson["dependent_sigmoid"].contains("cutoff"));
  const RenderResult r = RunPreparedRender(d, plan);
  EXPECT_GT(plan.Renderer->GetDependentEmptyFraction(), 0.5);
  const auto * px = r.Picture->GetBufferPointer();
  const unsigned w = 40, h = 32;
  for (unsigned corner : { 0u, w - 1, (h - 1) * w, h * w - 1 })
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(px[corner][k], 0) << corner;
  // The sphere is seen: the centre pixel is bright.
  EXPECT_GT(px[(h / 2) * w + w / 2][0], 0);
}
