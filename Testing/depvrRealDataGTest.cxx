// Command-line tests of issue 3: geometry errors of the reader (exit 2, one error line, no output),
// register on a small synthetic pair, and the real pair (mricron-data) end to end.
#include "depvrCommandLineTesting.h"
#include "depvrCommands.h"
#include "depvrVolumeIO.h"
#include "nlohmann/json.hpp"
#include "gtest/gtest.h"
#include <algorithm>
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
  EXPECT_EQ(CountFiles(dir), 0);
}
