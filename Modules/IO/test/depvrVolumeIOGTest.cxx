#include "depvrVolumeIO.h"
#include "gtest/gtest.h"
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

using namespace depvr;

namespace
{
std::string
TempDir()
{
  char pattern[] = "/tmp/depvrIOXXXXXX";
  return ::mkdtemp(pattern);
}

int
CountFiles(const std::string & dir)
{
  int n = 0;
  DIR * d = ::opendir(dir.c_str());
  while (dirent * e = ::readdir(d))
  {
    if (std::string(e->d_name) != "." && std::string(e->d_name) != "..")
      ++n;
  }
  ::closedir(d);
  return n;
}

VolumeType::Pointer
Oblique()
{
  auto v = VolumeType::New();
  VolumeType::RegionType region;
  VolumeType::SizeType size{ { 5, 6, 7 } };
  region.SetSize(size);
  v->SetRegions(region);
  const double spacing[3] = { 0.8, 1.5, 2.5 };
  v->SetSpacing(spacing);
  VolumeType::PointType origin;
  origin[0] = -10, origin[1] = 4, origin[2] = 33;
  v->SetOrigin(origin);
  VolumeType::DirectionType d;
  const double c = std::cos(0.4), s = std::sin(0.4);
  d(0, 0) = c, d(0, 1) = 0, d(0, 2) = s;
  d(1, 0) = 0, d(1, 1) = 1, d(1, 2) = 0;
  d(2, 0) = -s, d(2, 1) = 0, d(2, 2) = c;
  v->SetDirection(d);
  v->Allocate();
  for (std::size_t i = 0; i < region.GetNumberOfPixels(); ++i)
    v->GetBufferPointer()[i] = static_cast<float>(i) * 0.5f - 3.0f;
  return v;
}
} // namespace

TEST(VolumeIO, NiftiRoundTripKeepsGeometryAndValues)
{
  const std::string dir = TempDir();
  const auto v = Oblique();
  {
    AtomicOutputs out;
    out.Write(v.GetPointer(), dir + "/v.nii.gz");
    out.Commit();
  }
  const auto w = ReadVolume(dir + "/v.nii.gz");
  EXPECT_EQ(w->GetLargestPossibleRegion().GetSize(), v->GetLargestPossibleRegion().GetSize());
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_NEAR(w->GetSpacing()[a], v->GetSpacing()[a], 1e-5);
    EXPECT_NEAR(w->GetOrigin()[a], v->GetOrigin()[a], 1e-4);
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(w->GetDirection()(a, b), v->GetDirection()(a, b), 1e-5);
  }
  EXPECT_EQ(w->GetBufferPointer()[17], v->GetBufferPointer()[17]);
  const VolumeHeader h = ReadVolumeHeader(dir + "/v.nii.gz");
  EXPECT_EQ(h.PixelType, "float");
  EXPECT_NEAR(h.Direction[0][2], std::sin(0.4), 1e-5); // rows, as the matrix is written
}

TEST(VolumeIO, RefusesMissingEmptyGarbageAndDirectories)
{
  const std::string dir = TempDir();
  EXPECT_THROW(ReadVolume(dir + "/missing.nii"), UserError);
  EXPECT_THROW(ReadVolume(dir), UserError);
  std::ofstream(dir + "/empty.nii").close();
  EXPECT_THROW(ReadVolume(dir + "/empty.nii"), UserError);
  std::ofstream(dir + "/garbage.nii") << "this is not an image at all, just some text padding padding padding";
  EXPECT_THROW(ReadVolume(dir + "/garbage.nii"), UserError);
  std::ofstream(dir + "/garbage.nrrd") << "NRRD0004\ntype: float\ndimension: 3\nsizes: 10 10 10\n";
  EXPECT_THROW(ReadVolume(dir + "/garbage.nrrd"), UserError);
}

// ITK's factory would hand a PNG signature to libpng, which aborts the process on a corrupt
// header (found by the ReadVolume fuzzer): formats depvr does not read are refused by name,
// whatever the extension says.
TEST(VolumeIO, RefusesPicturesAndCorruptPngHeadersWithoutReadingThem)
{
  const std::string dir = TempDir();
  std::string png("\x89PNG\r\n\x1a\n", 8);
  png += std::string(120, '\0');
  for (const char * name : { "/png.nii", "/png.png", "/png.nrrd" })
  {
    std::ofstream(dir + name, std::ios::binary) << png;
    EXPECT_THROW(ReadVolume(dir + name), UserError) << name;
    EXPECT_THROW(ReadVolumeHeader(dir + name), UserError) << name;
  }
}

// ITK's MetaIO overruns a heap buffer on a header line with NUL or non-ASCII bytes (found by the
// ReadVolume fuzzer; AddressSanitizer sees it): such headers are refused before ITK parses them,
// while a text header with binary data after ElementDataFile still reads.
TEST(VolumeIO, RefusesMetaImageHeadersThatAreNotText)
{
  const std::string dir = TempDir();
  std::string bad = "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementSpacing = 1 1 1\n"
                    "ElementType = MET_FLOAT";
  bad += std::string(20, '\xff') + std::string("\x0b\x00\x00\x00", 4) + std::string(12, '\xff');
  std::ofstream(dir + "/bad.mha", std::ios::binary) << bad;
  for (int header = 0; header < 2; ++header)
  {
    try
    {
      header ? static_cast<void>(ReadVolumeHeader(dir + "/bad.mha")) : static_cast<void>(ReadVolume(dir + "/bad.mha"));
      ADD_FAILURE() << "read a MetaImage header that is not text";
    }
    catch (const UserError & e)
    {
      // Refused by the text check, before ITK's parser saw it.
      EXPECT_NE(std::string(e.what()).find("is not text"), std::string::npos) << e.what();
    }
  }

  std::string good = "ObjectType = Image\nNDims = 3\nDimSize = 2 1 1\nElementSpacing = 1 1 1\n"
                     "ElementType = MET_FLOAT\nElementDataFile = LOCAL\n";
  const float voxels[2] = { 1.5f, -2.0f };
  good.append(reinterpret_cast<const char *>(voxels), sizeof voxels); // binary after the header
  std::ofstream(dir + "/good.mha", std::ios::binary) << good;
  const auto image = ReadVolume(dir + "/good.mha");
  EXPECT_EQ(image->GetBufferPointer()[0], 1.5f);
  EXPECT_EQ(image->GetBufferPointer()[1], -2.0f);
}

TEST(VolumeIO, RefusesVolumesAboveTheMemoryLimitBeforeReading)
{
  const std::string dir = TempDir();
  AtomicOutputs out;
  out.Write(Oblique().GetPointer(), dir + "/v.nrrd");
  out.Commit();
  try
  {
    ReadVolume(dir + "/v.nrrd", 100);
    FAIL() << "expected a UserError";
  }
  catch (const UserError & e)
  {
    EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos);
  }
}

TEST(VolumeIO, UncommittedOutputsLeaveNoFile)
{
  const std::string dir = TempDir();
  {
    AtomicOutputs out;
    out.Write(Oblique().GetPointer(), dir + "/a.nrrd");
    out.WriteText("{}", dir + "/a.json");
    EXPECT_EQ(CountFiles(dir), 2); // temporaries
  }
  EXPECT_EQ(CountFiles(dir), 0);
}

namespace
{
std::string
Contents(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
} // namespace

TEST(VolumeIO, AFailedRenameInCommitPutsEveryEarlierDestinationBack)
{
  const std::string dir = TempDir();
  std::ofstream(dir + "/old.json", std::ios::binary) << "previous contents";
  {
    AtomicOutputs out;
    out.WriteText("new contents", dir + "/old.json"); // exists: must get its old bytes back
    out.WriteText("{}", dir + "/fresh.json");         // did not exist: must not be left behind
    out.WriteText("{}", dir + "/blocked.json");
    // A non-empty directory in the last destination's place: rename() cannot replace it.
    ASSERT_EQ(::mkdir((dir + "/blocked.json").c_str(), 0755), 0);
    std::ofstream(dir + "/blocked.json/keep") << "x";
    try
    {
      out.Commit();
      FAIL() << "Commit over a non-empty directory succeeded";
    }
    catch (const UserError & e)
    {
      EXPECT_NE(std::string(e.what()).find("blocked.json"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(Contents(dir + "/old.json"), "previous contents");
  EXPECT_NE(::access((dir + "/fresh.json").c_str(), F_OK), 0);
  EXPECT_EQ(CountFiles(dir), 2); // old.json and the directory: no temporary, no backup left
}

TEST(VolumeIO, CommitReplacesExistingDestinationsAndLeavesNoBackup)
{
  const std::string dir = TempDir();
  std::ofstream(dir + "/a.json", std::ios::binary) << "previous";
  {
    AtomicOutputs out;
    out.WriteText("one", dir + "/a.json");
    out.WriteText("two", dir + "/b.json");
    out.Commit();
  }
  EXPECT_EQ(Contents(dir + "/a.json"), "one");
  EXPECT_EQ(Contents(dir + "/b.json"), "two");
  EXPECT_EQ(CountFiles(dir), 2);
}

TEST(VolumeIO, OutputPathChecksExtensionDirectoryAndWritability)
{
  const std::string dir = TempDir();
  EXPECT_NO_THROW(CheckOutputPath(dir + "/x.png", "-o", true, false));
  EXPECT_THROW(CheckOutputPath(dir + "/x.jpg", "-o", true, false), UserError);
  EXPECT_THROW(CheckOutputPath(dir + "/x.png", "--output-depth", false, true), UserError);
  EXPECT_NO_THROW(CheckOutputPath(dir + "/x.nii.gz", "--output-depth", false, true));
  EXPECT_THROW(CheckOutputPath(dir + "/no/such/x.png", "-o", true, false), UserError);
  ::mkdir((dir + "/d.png").c_str(), 0755);
  EXPECT_THROW(CheckOutputPath(dir + "/d.png", "-o", true, false), UserError);
}

TEST(VolumeIO, TransformFilesMustHoldOneLinearTransform)
{
  const std::string dir = TempDir();
  std::ofstream(dir + "/t.tfm") << "#Insight Transform File V1.0\n#Transform 0\n"
                                   "Transform: Euler3DTransform_double_3_3\n"
                                   "Parameters: 0 0 0 1 2 3\nFixedParameters: 0 0 0 0\n";
  const auto t = ReadAffineTransform(dir + "/t.tfm");
  EXPECT_DOUBLE_EQ(t->GetOffset()[1], 2.0);
  std::ofstream(dir + "/bad.tfm") << "not a transform";
  EXPECT_THROW(ReadAffineTransform(dir + "/bad.tfm"), UserError);
  EXPECT_THROW(ReadAffineTransform(dir + "/missing.tfm"), UserError);
}

// ITK's text reader fills missing parameters with 0, drops extra ones and stops at nan or junk:
// each of these moved the dependent silently. A translation, which is rigid, is read.
TEST(VolumeIO, TransformFilesWithTheWrongNumberOfParametersOrNonNumbersAreRefused)
{
  const std::string dir = TempDir();
  auto euler = [&](const std::string & name, const std::string & parameters, const std::string & fixed) {
    std::ofstream(dir + "/" + name) << "#Insight Transform File V1.0\n#Transform 0\n"
                                       "Transform: Euler3DTransform_double_3_3\nParameters: "
                                    << parameters << "\nFixedParameters: " << fixed << "\n";
    return dir + "/" + name;
  };
  for (const char * parameters : { "0 0 0 1 2", "0 0 0 1 2 3 4", "0 0 nan 1 2 3", "0 0 0 1 2 inf",
                                          "0 0 0 1 2 3x", "0 0 0 1 2 junk" })
  {
    EXPECT_THROW(ReadAffineTransform(euler("p.tfm", parameters, "0 0 0 0")), UserError) << parameters;
  }
  EXPECT_THROW(ReadAffineTransform(euler("f.tfm", "0 0 0 1 2 3", "0 0 nan 0")), UserError);
  EXPECT_THROW(ReadAffineTransform(euler("g.tfm", "0 0 0 1 2 3", "0 0 0 0 0")), UserError);
  // The centre alone, as ITK 3 wrote it, is still read.
  EXPECT_DOUBLE_EQ(ReadAffineTransform(euler("old.tfm", "0 0 0 1 2 3", "0 0 0"))->GetOffset()[2], 3.0);
  // Keys as ITK reads them (indented, a space before the colon), every line, and no line at all.
  auto text = [&](const std::string & name, const std::string & body) {
    std::ofstream(dir + "/" + name) << "#Insight Transform File V1.0\n#Transform 0\n"
                                       "Transform: Euler3DTransform_double_3_3\n"
                                    << body;
    return dir + "/" + name;
  };
  EXPECT_THROW(ReadAffineTransform(text("i.tfm", "  Parameters: 0 0 0 1 2 3 4\nFixedParameters: 0 0 0 0\n")), UserError);
  EXPECT_THROW(ReadAffineTransform(text("s.tfm", "Parameters : 0 0 0 1 2\nFixedParameters: 0 0 0 0\n")), UserError);
  EXPECT_THROW(ReadAffineTransform(text("n.tfm", "FixedParameters: 0 0 0 0\n")), UserError);
  EXPECT_THROW(ReadAffineTransform(text("r.tfm", "Parameters: 0 0 0 1 2 3\nFixedParameters: 0 0 0 0\nParameters: 0 0 0 1\n")),
               UserError);
  EXPECT_DOUBLE_EQ(
    ReadAffineTransform(text("crlf.tfm", "Parameters: 0 0 0 1 2 3e0 \r\nFixedParameters: 0 0 0 0\r\n"))->GetOffset()[2], 3.0);
  // Non-linear transforms are refused as such, not for their parameter counts.
  std::ofstream(dir + "/composite.tfm") << "#Insight Transform File V1.0\n#Transform 0\n"
                                           "Transform: CompositeTransform_double_3_3\n#Transform 1\n"
                                           "Transform: AffineTransform_double_3_3\n"
                                           "Parameters: 1 0 0 0 1 0 0 0 1 0 0 0\nFixedParameters: 0 0 0\n";
  try
  {
    ReadAffineTransform(dir + "/composite.tfm");
    ADD_FAILURE() << "a composite transform was read";
  }
  catch (const UserError & e)
  {
    EXPECT_EQ(std::string(e.what()).find("numbers"), std::string::npos) << e.what();
  }

  std::ofstream(dir + "/shift.tfm") << "#Insight Transform File V1.0\n#Transform 0\n"
                                       "Transform: TranslationTransform_double_3_3\nParameters: 1 -2 3.5\n"
                                       "FixedParameters: 0 0 0\n"; // ignored by ITK for this class
  std::ofstream(dir + "/identity.tfm") << "#Insight Transform File V1.0\n#Transform 0\n"
                                          "Transform: IdentityTransform_double_3_3\nParameters:\nFixedParameters:\n";
  const auto same = ReadAffineTransform(dir + "/identity.tfm");
  EXPECT_TRUE(same->GetMatrix().GetVnlMatrix().is_identity());
  EXPECT_EQ(same->GetOffset().GetNorm(), 0.0);
  const auto shift = ReadAffineTransform(dir + "/shift.tfm");
  itk::Point<double, 3> p;
  p[0] = 10.0;
  p[1] = 20.0;
  p[2] = 30.0;
  const auto q = shift->TransformPoint(p);
  EXPECT_DOUBLE_EQ(q[0], 11.0);
  EXPECT_DOUBLE_EQ(q[1], 18.0);
  EXPECT_DOUBLE_EQ(q[2], 33.5);
}
