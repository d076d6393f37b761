// Command-line tests of issue 3: geometry errors of the reader (exit 2, one error line, no output),
// register on a small synthetic pair, and the real pair (mricron-data) end to end.
#include "depvrCommandLineTesting.h"
#include "depvrCommands.h"
#include "depvrVolumeIO.h"
#include "itkImageFileReader.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "nlohmann/json.hpp"
#include "gtest/gtest.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <dirent.h>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

using namespace depvr;

namespace
{
using depvr::testing::Exists;
using depvr::testing::Result;
using depvr::testing::TempDir;
const auto RunDepvr = depvr::testing::RunCommand;

using depvr::testing::CountFiles;

/** A MetaImage with a text header and float data of n voxels (n from DimSize unless given). */
void
WriteMha(const std::string & path, const std::string & dims, const std::string & spacing, const std::string & matrix,
         std::size_t voxels)
{
  std::ofstream f(path, std::ios::binary);
  f << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
    << "TransformMatrix = " << matrix << "\nOffset = 0 0 0\nElementSpacing = " << spacing << "\nDimSize = " << dims
    << "\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n";
  const std::vector<float> data(voxels, 1.0f);
  f.write(reinterpret_cast<const char *>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(float)));
}

const char * kIdentity = "1 0 0 0 1 0 0 0 1";
} // namespace

class GeometryErrors : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    m_In = TempDir();
    m_Out = TempDir();
    WriteMha(m_In + "/good.mha", "4 4 4", "1 1 1", kIdentity, 64);
  }
  /** info and render both refuse the file with exit 2, one error line naming it, and no output. */
  void
  ExpectRefused(const std::string & file, const std::string & why, const std::vector<std::string> & extra = {})
  {
    std::vector<std::string> info{ "info", file };
    info.insert(info.end(), extra.begin(), extra.end());
    const Result a = RunDepvr(info);
    EXPECT_EQ(a.Status, 2) << a.Err;
    EXPECT_EQ(a.Err.rfind("depvr: error: ", 0), 0u) << a.Err;
    EXPECT_NE(a.Err.find(why), std::string::npos) << a.Err;
    EXPECT_EQ(std::count(a.Err.begin(), a.Err.end(), '\n'), 1) << a.Err;
    EXPECT_TRUE(a.Out.empty()) << a.Out;
    std::vector<std::string> render{ "render", "--reference", file, "--dependent", m_In + "/good.mha", "--size", "8x8",
                                     "-o", m_Out + "/x.png" };
    for (const auto & e : extra)
      render.push_back(e == "--frame" ? "--reference-frame" : e);
    const Result b = RunDepvr(render);
    EXPECT_EQ(b.Status, 2) << b.Err;
    EXPECT_NE(b.Err.find(why), std::string::npos) << b.Err;
    EXPECT_EQ(CountFiles(m_Out), 0);
  }
  std::string m_In, m_Out;
};

TEST_F(GeometryErrors, ZeroSpacingIsRefused)
{
  WriteMha(m_In + "/z.mha", "4 4 4", "1 0 1", kIdentity, 64);
  ExpectRefused(m_In + "/z.mha", "spacing");
}

TEST_F(GeometryErrors, NegativeSpacingIsRefused)
{
  WriteMha(m_In + "/n.mha", "4 4 4", "1 1 -2", kIdentity, 64);
  ExpectRefused(m_In + "/n.mha", "spacing");
}

TEST_F(GeometryErrors, NonFiniteSpacingIsRefused)
{
  std::ofstream f(m_In + "/nan.nrrd", std::ios::binary);
  f << "NRRD0004\ntype: float\ndimension: 3\nspace: left-posterior-superior\nsizes: 4 4 4\n"
       "space directions: (1,0,0) (0,inf,0) (0,0,1)\nencoding: raw\nendian: little\nspace origin: (0,0,0)\n\n";
  const std::vector<float> data(64, 1.0f);
  f.write(reinterpret_cast<const char *>(data.data()), 64 * sizeof(float));
  f.close();
  ExpectRefused(m_In + "/nan.nrrd", "nan.nrrd");
}

TEST_F(GeometryErrors, SingularDirectionIsRefused)
{
  WriteMha(m_In + "/s.mha", "4 4 4", "1 1 1", "1 0 0 1 0 0 0 0 1", 64);
  ExpectRefused(m_In + "/s.mha", "direction");
}

TEST_F(GeometryErrors, NonOrthonormalDirectionIsRefused)
{
  WriteMha(m_In + "/shear.mha", "4 4 4", "1 1 1", "1 0 0 0.5 1 0 0 0 1", 64);
  ExpectRefused(m_In + "/shear.mha", "orthonormal");
}

TEST_F(GeometryErrors, EmptyImageIsRefused)
{
  WriteMha(m_In + "/e.mha", "4 0 4", "1 1 1", kIdentity, 0);
  ExpectRefused(m_In + "/e.mha", "e.mha");
}

TEST_F(GeometryErrors, DataShorterThanTheHeaderIsRefused)
{
  WriteMha(m_In + "/short.mha", "4 4 4", "1 1 1", kIdentity, 40);
  ExpectRefused(m_In + "/short.mha", "shorter than the header");
}

TEST_F(GeometryErrors, VolumeAboveTheMemoryLimitIsRefused)
{
  ExpectRefused(m_In + "/good.mha", "memory limit", { "--memory-limit", "100" });
}

TEST_F(GeometryErrors, FrameOutOfRangeIsRefused)
{
  ExpectRefused(m_In + "/good.mha", "frame 1 is out of range", { "--frame", "1" });
}

TEST_F(GeometryErrors, GoodFileIsAccepted)
{
  const Result r = RunDepvr({ "info", m_In + "/good.mha" });
  EXPECT_EQ(r.Status, 0) << r.Err;
  const auto j = nlohmann::json::parse(r.Out);
  EXPECT_EQ(j["format"], "MetaImage");
  EXPECT_EQ(j["frames"], 1);
}

namespace
{
const std::string kTemplates = "/usr/share/mricron/templates";
bool
MricronData()
{
  return Exists(kTemplates + "/ch2bet.nii.gz") && Exists(kTemplates + "/aal.nii.gz");
}
} // namespace

// The target: on the simulated PET, mean TRE over the brain <= 1 mm. Takes ~10 s.
TEST(RealData, SimulatedPETIsRegisteredWithinOneMillimetreAndRenders)
{
  if (!MricronData())
    GTEST_SKIP() << "mricron-data is not installed (scripts/install-deps.sh installs it)";
  const std::string dir = TempDir();
  const std::string mri = kTemplates + "/ch2bet.nii.gz";
  Result r = RunDepvr({ "simulate-pet", "--mri", mri, "--atlas", kTemplates + "/aal.nii.gz", "-o", dir + "/pet.nii.gz",
                   "--true-transform", dir + "/T_true.tfm", "--seed", "3" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  const VolumeHeader h = ReadVolumeHeader(dir + "/pet.nii.gz");
  EXPECT_DOUBLE_EQ(h.Spacing[0], 2.0);
  r = RunDepvr({ "register", "--fixed", mri, "--moving", dir + "/pet.nii.gz", "-o", dir + "/T.tfm", "--true-transform",
            dir + "/T_true.tfm", "--resampled", dir + "/pet_on_mri.nii.gz" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  EXPECT_NE(r.Err.find("level 3/3"), std::string::npos) << r.Err;
  std::ifstream sidecar(dir + "/T.json");
  const auto j = nlohmann::json::parse(sidecar);
  EXPECT_LE(j["target_registration_error_mm"]["mean"].get<double>(), 1.0) << j.dump(2);
  EXPECT_LT(j["final_metric"].get<double>(), 0.0);
  EXPECT_NO_THROW(ReadAffineTransform(dir + "/T.tfm"));
  const VolumeHeader resampled = ReadVolumeHeader(dir + "/pet_on_mri.nii.gz");
  EXPECT_EQ(resampled.Size, ReadVolumeHeader(mri).Size);
  r = RunDepvr({ "render", "--reference", mri, "--dependent", dir + "/pet.nii.gz", "--transform", dir + "/T.tfm", "--view",
            "left", "--size", "64x64", "--gradient-weight", "0.3", "--ref-window", "30,130", "-o", dir + "/left.png" });
  ASSERT_EQ(r.Status, 0) << r.Err;
  EXPECT_TRUE(Exists(dir + "/left.png"));
}

TEST(RealData, RegisterRefusesBadOptionsBeforeWriting)
{
  if (!MricronData())
    GTEST_SKIP() << "mricron-data is not installed";
  const std::string dir = TempDir();
  const std::string mri = kTemplates + "/ch2bet.nii.gz";
  Result r = RunDepvr({ "register", "--fixed", mri, "--moving", mri, "-o", dir + "/T.png" });
  EXPECT_EQ(r.Status, 2) << r.Err;
  r = RunDepvr({ "register", "--fixed", mri, "--moving", mri, "-o", dir + "/T.tfm", "--interpolation", "cubic" });
  EXPECT_EQ(r.Status, 2) << r.Err;
  r = RunDepvr({ "register", "--fixed", mri, "--moving", dir + "/missing.nii", "-o", dir + "/T.tfm" });
  EXPECT_EQ(r.Status, 2) << r.Err;
  for (const char * fwhm : { "-1", "nan", "100" })
  {
    r = RunDepvr({ "register", "--fixed", mri, "--moving", mri, "-o", dir + "/T.tfm", "--fixed-fwhm", fwhm });
    EXPECT_EQ(r.Status, 2) << fwhm << ": " << r.Err;
    EXPECT_NE(r.Err.find("--fixed-fwhm"), std::string::npos) << r.Err;
  }
  for (const auto & bad : std::vector<std::pair<std::string, std::string>>{
         { "--outlier-fraction", "-0.1" }, { "--outlier-fraction", "0.9" }, { "--outlier-fraction", "nan" },
         { "--outlier-sigma", "0" }, { "--outlier-sigma", "nan" }, { "--outlier-bins", "2" } })
  {
    r = RunDepvr({ "register", "--fixed", mri, "--moving", mri, "-o", dir + "/T.tfm", bad.first, bad.second });
    EXPECT_EQ(r.Status, 2) << bad.first << " " << bad.second << ": " << r.Err;
    EXPECT_NE(r.Err.find(bad.first), std::string::npos) << r.Err;
  }
  EXPECT_EQ(CountFiles(dir), 0);
}

// Issue 19: dynamic frames of simulate-pet. The kinetic model is written out here from its
// documentation (depvrSimulatedPET.h, docs/real-data.md), not taken from the code under test.
namespace
{
double
TissueCurve(double t) // U(t): Patlak-like trapping, 1 at the static scan's mid-time (3000 s)
{
  return (1.0 - std::exp(-t / 1500.0)) / (1.0 - std::exp(-3000.0 / 1500.0));
}
double
BloodCurve(double t) // Cb(t), uptake units
{
  return 60.0 * std::exp(-t / 120.0) + 2.0;
}
constexpr double kBloodVolume = 0.05;

std::vector<std::string>
SimulateArgs(const std::string & dir, const std::string & name, const std::vector<std::string> & extra)
{
  std::vector<std::string> a{ "simulate-pet", "--mri", kTemplates + "/ch2bet.nii.gz", "--atlas",
                              kTemplates + "/aal.nii.gz", "-o", dir + "/" + name, "--true-transform",
                              dir + "/" + name + ".tfm", "--seed", "5", "--voxel-size", "3" };
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}
} // namespace

// Noise-free frames follow frame(t) = S U(t) + Vb M Cb(t) with S the static PET: the residual
// frame - S U(t) is the blood term, whose frames are in the ratio Cb(tk)/Cb(t0) voxel by voxel
// and at most Vb Cb(t) (M <= 1, reaching ~1 inside the brain). The 4D file is read frame by
// frame through render and register, a frame past the end is refused. About 6 s.
TEST(RealData, DynamicFramesFollowTheKineticModelAndAreReadFrameByFrame)
{
  if (!MricronData())
    GTEST_SKIP() << "mricron-data is not installed";
  const std::string dir = TempDir();
  Result r = RunDepvr(SimulateArgs(dir, "static.nii.gz", { "--noise", "0" }));
  ASSERT_EQ(r.Status, 0) << r.Err;
  r = RunDepvr(SimulateArgs(dir, "dyn.nii.gz", { "--noise", "0", "--frame-duration", "30,60,600" }));
  ASSERT_EQ(r.Status, 0) << r.Err;
  const VolumeHeader h = ReadVolumeHeader(dir + "/dyn.nii.gz");
  ASSERT_EQ(h.Dimensions, 4u);
  EXPECT_EQ(h.Frames, 3u);
  EXPECT_DOUBLE_EQ(h.Spacing[3], 30.0); // pixdim[4]: the first frame's duration (they differ)
  EXPECT_DOUBLE_EQ(h.Spacing[0], 3.0);
  std::ifstream sidecarFile(dir + "/dyn.json");
  const auto j = nlohmann::json::parse(sidecarFile);
  EXPECT_EQ(j["FrameTimesStart"], nlohmann::json::parse("[0.0, 30.0, 90.0]")) << j.dump(2);
  EXPECT_EQ(j["FrameDuration"], nlohmann::json::parse("[30.0, 60.0, 600.0]")) << j.dump(2);
  const double mid[3] = { 15.0, 60.0, 390.0 };

  const auto s = ReadVolume(dir + "/static.nii.gz");
  const std::size_t n = s->GetLargestPossibleRegion().GetNumberOfPixels();
  std::vector<VolumeType::Pointer> f;
  for (uint64_t k = 0; k < 3; ++k)
  {
    ReadOptions o;
    o.Frame = k;
    f.push_back(ReadVolume(dir + "/dyn.nii.gz", o));
    ASSERT_EQ(f[k]->GetLargestPossibleRegion().GetNumberOfPixels(), n);
    EXPECT_LT(f[k]->GetOrigin().EuclideanDistanceTo(s->GetOrigin()), 1e-3);
  }
  double maxBlood[3] = { 0, 0, 0 }, worstRatio = 0.0;
  std::size_t compared = 0, outside = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double sv = s->GetBufferPointer()[i];
    double blood[3];
    for (int k = 0; k < 3; ++k)
    {
      blood[k] = f[k]->GetBufferPointer()[i] - sv * TissueCurve(mid[k]);
      maxBlood[k] = std::max(maxBlood[k], blood[k]);
      ASSERT_GE(blood[k], -1e-4 * (1.0 + sv)) << "voxel " << i << " frame " << k;
    }
    if (blood[0] > 0.02) // well inside the blurred brain mask: ratios are exact up to float rounding
    {
      ++compared;
      for (int k = 1; k < 3; ++k)
        worstRatio = std::max(worstRatio, std::abs(blood[k] / blood[0] - BloodCurve(mid[k]) / BloodCurve(mid[0])));
    }
    if (sv == 0.0f)
    {
      ++outside;
      for (int k = 0; k < 3; ++k)
        ASSERT_LE(std::abs(blood[k]), 1e-6) << "activity outside the head, voxel " << i << " frame " << k;
    }
  }
  EXPECT_GT(compared, n / 20);
  EXPECT_GT(outside, n / 20);
  EXPECT_LT(worstRatio, 2e-3);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_LE(maxBlood[k], kBloodVolume * BloodCurve(mid[k]) * 1.001) << k;
    EXPECT_GE(maxBlood[k], kBloodVolume * BloodCurve(mid[k]) * 0.95) << k;
  }
  // The tissue rises and the blood falls: the early frame is the blood's, the late one the tissue's.
  EXPECT_GT(maxBlood[0], 5.0 * maxBlood[2]);

  // Every command reads frame k of the 4D file; one past the end is refused in one line, exit 2.
  const std::string mri = kTemplates + "/ch2bet.nii.gz";
  r = RunDepvr({ "render", "--reference", mri, "--dependent", dir + "/dyn.nii.gz", "--dependent-frame", "2", "--size",
                 "24x24", "-o", dir + "/f2.png" });
  EXPECT_EQ(r.Status, 0) << r.Err;
  for (const auto & bad : std::vector<std::vector<std::string>>{
         { "render", "--reference", mri, "--dependent", dir + "/dyn.nii.gz", "--dependent-frame", "3", "--size", "24x24",
           "-o", dir + "/f3.png" },
         { "register", "--fixed", mri, "--moving", dir + "/dyn.nii.gz", "--moving-frame", "3", "-o", dir + "/T3.tfm" },
         { "info", dir + "/dyn.nii.gz", "--frame", "3" } })
  {
    r = RunDepvr(bad);
    EXPECT_EQ(r.Status, 2) << bad[0] << ": " << r.Err;
    EXPECT_NE(r.Err.find("out of range"), std::string::npos) << r.Err;
    EXPECT_EQ(std::count(r.Err.begin(), r.Err.end(), '\n'), 1) << r.Err;
  }
  EXPECT_FALSE(Exists(dir + "/f3.png"));
  EXPECT_FALSE(Exists(dir + "/T3.tfm"));
}

// Each frame's noise has the standard deviation of its counts: the static model's
// sqrt(noise^2 v 10 + background^2) times sqrt(1200 s / duration), so a 60 s frame is sqrt(10)
// times noisier than a 600 s one. The normalised residuals of each frame have unit spread. ~5 s.
TEST(RealData, DynamicFrameNoiseFollowsEachFramesCounts)
{
  if (!MricronData())
    GTEST_SKIP() << "mricron-data is not installed";
  const std::string dir = TempDir();
  const std::vector<std::string> frames{ "--frames", "2", "--frame-duration", "60,600" };
  std::vector<std::string> clean{ "--noise", "0" }, noisy{ "--noise", "0.1", "--noise-model", "scanner",
                                                          "--background-noise", "0.2" };
  clean.insert(clean.end(), frames.begin(), frames.end());
  noisy.insert(noisy.end(), frames.begin(), frames.end());
  Result r = RunDepvr(SimulateArgs(dir, "clean.nii", clean));
  ASSERT_EQ(r.Status, 0) << r.Err;
  r = RunDepvr(SimulateArgs(dir, "noisy.nii", noisy));
  ASSERT_EQ(r.Status, 0) << r.Err;
  const double duration[2] = { 60.0, 600.0 };
  double spread[2];
  for (uint64_t k = 0; k < 2; ++k)
  {
    ReadOptions o;
    o.Frame = k;
    const auto c = ReadVolume(dir + "/clean.nii", o);
    const auto v = ReadVolume(dir + "/noisy.nii", o);
    const std::size_t n = c->GetLargestPossibleRegion().GetNumberOfPixels();
    double sum = 0.0, sum2 = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const double m = c->GetBufferPointer()[i];
      const double sigma = std::sqrt(0.1 * 0.1 * std::max(0.0, m) * 10.0 + 0.2 * 0.2) * std::sqrt(1200.0 / duration[k]);
      const double z = (v->GetBufferPointer()[i] - m) / sigma;
      sum += z;
      sum2 += z * z;
    }
    const double mean = sum / n;
    spread[k] = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 0.02) << "frame " << k;
    EXPECT_NEAR(spread[k], 1.0, 0.02) << "frame " << k;
  }
}

TEST(RealData, DynamicFrameOptionsAreValidatedBeforeWriting)
{
  const std::string dir = TempDir();
  const std::vector<std::vector<std::string>> bad{ { "--frames", "0" },
                                                   { "--frames", "-2" },
                                                   { "--frames", "2", "--frame-duration", "0" },
                                                   { "--frames", "2", "--frame-duration", "-60" },
                                                   { "--frame-duration", "nan" },
                                                   { "--frame-duration", "60,inf" },
                                                   { "--frame-duration", "60,x" },
                                                   { "--frames", "3", "--frame-duration", "60,120" },
                                                   { "--frames", "2", "-o", dir + "/pet.mha" } };
  for (const auto & extra : bad)
  {
    std::vector<std::string> a{ "simulate-pet", "--mri", kTemplates + "/ch2bet.nii.gz", "--atlas",
                                kTemplates + "/aal.nii.gz", "-o", dir + "/pet.nii.gz", "--true-transform",
                                dir + "/T.tfm" };
    a.insert(a.end(), extra.begin(), extra.end());
    const Result r = RunDepvr(a);
    EXPECT_EQ(r.Status, 2) << extra[0] << " " << extra[1] << ": " << r.Err;
    EXPECT_EQ(r.Err.rfind("depvr: error: ", 0), 0u) << r.Err;
    EXPECT_EQ(std::count(r.Err.begin(), r.Err.end(), '\n'), 1) << r.Err;
  }
  EXPECT_EQ(CountFiles(dir), 0);
}

// Issue 19: the full-head T1 (ch2.nii.gz, not brain-extracted) renders its head with the default
// transfer functions. Independently of the renderer: the head is the volume's voxels above an Otsu
// threshold (256-bin histogram), projected orthographically onto the picture grid with DESIGN.md's
// camera (named view's axes; the voxel-centre box fitted with a 5% margin on each side, square
// pixels, centred). Pixels of that silhouette eroded by 2 are coloured (>= 95%), pixels outside it
// dilated by 2 keep the background colour exactly. Two views, 96x96. About 2 s.
namespace
{
double
OtsuThreshold(const VolumeType * v)
{
  const float * p = v->GetBufferPointer();
  const std::size_t n = v->GetLargestPossibleRegion().GetNumberOfPixels();
  const auto [lo, hi] = std::minmax_element(p, p + n);
  const int bins = 256;
  const double width = (*hi - *lo) / bins;
  std::vector<double> h(bins, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    h[std::min(bins - 1, static_cast<int>((p[i] - *lo) / width))] += 1.0;
  double total = 0.0;
  for (int b = 0; b < bins; ++b)
    total += b * h[b];
  double w0 = 0.0, sum0 = 0.0, best = -1.0;
  int cut = 0;
  for (int b = 0; b < bins - 1; ++b)
  {
    w0 += h[b];
    sum0 += b * h[b];
    const double w1 = n - w0;
    if (w0 == 0.0 || w1 == 0.0)
      continue;
    const double m0 = sum0 / w0, m1 = (total - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best)
    {
      best = between;
      cut = b;
    }
  }
  return *lo + (cut + 1) * width;
}

std::vector<unsigned char>
Morph(const std::vector<unsigned char> & mask, int w, int h, int radius, bool dilate)
{
  std::vector<unsigned char> out(mask.size());
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      bool any = false, all = true;
      for (int dr = -radius; dr <= radius; ++dr)
        for (int dc = -radius; dc <= radius; ++dc)
        {
          const int rr = r + dr, cc = c + dc;
          const bool m = rr >= 0 && rr < h && cc >= 0 && cc < w && mask[rr * w + cc];
          any = any || m;
          all = all && m;
        }
      out[r * w + c] = dilate ? any : all;
    }
  return out;
}
} // namespace

TEST(RealData, FullHeadT1RendersItsHeadWithDefaultTransferFunctions)
{
  const std::string ch2 = kTemplates + "/ch2.nii.gz";
  if (!Exists(ch2))
    GTEST_SKIP() << "mricron-data is not installed";
  const std::string dir = TempDir();
  const auto volume = ReadVolume(ch2);
  const double threshold = OtsuThreshold(volume);
  const auto size = volume->GetLargestPossibleRegion().GetSize();
  // The voxel-centre box and its centre.
  itk::Point<double, 3> lo, hi;
  lo.Fill(1e300);
  hi.Fill(-1e300);
  for (int corner = 0; corner < 8; ++corner)
  {
    VolumeType::IndexType index;
    for (int a = 0; a < 3; ++a)
      index[a] = (corner >> a) & 1 ? static_cast<long>(size[a]) - 1 : 0;
    VolumeType::PointType x;
    volume->TransformIndexToPhysicalPoint(index, x);
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::min(lo[a], x[a]);
      hi[a] = std::max(hi[a], x[a]);
    }
  }
  const int W = 96, H = 96;
  struct View
  {
    std::string Name;
    std::array<double, 3> Right, Up;
  };
  for (const View & view : { View{ "anterior", { 1, 0, 0 }, { 0, 0, 1 } }, View{ "right", { 0, -1, 0 }, { 0, 0, 1 } } })
  {
    const std::string png = dir + "/" + view.Name + ".png";
    const Result r = RunDepvr({ "render", "--reference", ch2, "--mode", "reference", "--view", view.Name, "--size",
                                std::to_string(W) + "x" + std::to_string(H), "--threads", "2", "-o", png });
    ASSERT_EQ(r.Status, 0) << r.Err;
    double extentRight = 0.0, extentUp = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      extentRight += std::abs(view.Right[a]) * (hi[a] - lo[a]);
      extentUp += std::abs(view.Up[a]) * (hi[a] - lo[a]);
    }
    const double pixel = std::max(extentRight / W, extentUp / H) * 1.1; // 5% margin on each side
    std::ifstream sidecar(dir + "/" + view.Name + ".json");
    const auto camera = nlohmann::json::parse(sidecar)["camera"];
    EXPECT_NEAR(camera["pixel_spacing_mm"].get<double>(), pixel, 1e-6) << camera.dump();

    std::vector<unsigned char> silhouette(W * H, 0);
    std::size_t head = 0;
    for (itk::ImageRegionConstIteratorWithIndex<VolumeType> it(volume, volume->GetLargestPossibleRegion());
         !it.IsAtEnd(); ++it)
    {
      if (!(it.Get() > threshold))
        continue;
      ++head;
      VolumeType::PointType x;
      volume->TransformIndexToPhysicalPoint(it.GetIndex(), x);
      double u = 0.0, v = 0.0;
      for (int a = 0; a < 3; ++a)
      {
        const double d = x[a] - 0.5 * (lo[a] + hi[a]);
        u += d * view.Right[a];
        v += d * view.Up[a];
      }
      const int c = static_cast<int>(std::floor(W / 2.0 + u / pixel));
      const int row = static_cast<int>(std::floor(H / 2.0 - v / pixel));
      if (c >= 0 && c < W && row >= 0 && row < H)
        silhouette[row * W + c] = 1;
    }
    ASSERT_GT(head, volume->GetLargestPossibleRegion().GetNumberOfPixels() / 10);
    const auto inner = Morph(silhouette, W, H, 2, false);
    const auto outer = Morph(silhouette, W, H, 2, true);

    auto reader = itk::ImageFileReader<PictureType>::New();
    reader->SetFileName(png);
    reader->Update();
    const auto * picture = reader->GetOutput()->GetBufferPointer();
    std::size_t interior = 0, coloured = 0, outside = 0, off = 0;
    for (int i = 0; i < W * H; ++i)
    {
      const bool background = picture[i][0] == 0 && picture[i][1] == 0 && picture[i][2] == 0;
      if (inner[i])
      {
        ++interior;
        coloured += !background;
      }
      if (!outer[i])
      {
        ++outside;
        off += !background;
      }
    }
    EXPECT_GT(interior, static_cast<std::size_t>(W * H / 4)) << view.Name;
    EXPECT_GT(outside, static_cast<std::size_t>(W * H / 20)) << view.Name;
    EXPECT_GE(coloured, 0.95 * interior) << view.Name << ": " << coloured << " of " << interior << " head pixels";
    EXPECT_EQ(off, 0u) << view.Name << ": " << off << " of " << outside << " pixels off the head are not background";
    std::cerr << view.Name << ": Otsu threshold " << threshold << ", " << coloured << "/" << interior
              << " head pixels coloured, " << off << "/" << outside << " outside not background\n";
  }
}
