// The one reader (NIfTI with scaling and either byte order, 4D frames, DICOM series) and its
// geometry checks. NIfTI files are written here byte by byte from the NIfTI-1 specification, an
// implementation independent of ITK's writer; DICOM series with ITK's GDCMImageIO.
#include "depvrVolumeIO.h"
#include "itkGDCMImageIO.h"
#include "itkImageSeriesWriter.h"
#include "itkMetaDataObject.h"
#include "itkNumericSeriesFileNames.h"
#include "gtest/gtest.h"
#include <cmath>
#include <cstring>
#include <algorithm>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

using namespace depvr;

namespace
{
std::string
TempDir()
{
  char pattern[] = "/tmp/depvrReaderXXXXXX";
  return ::mkdtemp(pattern);
}

/** A NIfTI-1 single file (.nii) of int16 voxels raw[i] = i % 251 - 100 (plus 1000 per frame),
 * with an sform (RAS, mm) and scaling. */
struct NiftiSpec
{
  short Size[4] = { 6, 5, 4, 1 };
  float Spacing[3] = { 1.5f, 0.75f, 2.0f };
  float Rotation[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }; // RAS direction cosines (columns)
  float Offset[3] = { -20.f, 30.f, 5.f };                           // RAS mm of voxel 0
  float Slope = 1.f, Intercept = 0.f;
  bool BigEndian = false;
  std::size_t TruncateBytes = 0;
};

short
Raw(std::size_t i, std::size_t frame)
{
  return static_cast<short>(static_cast<long>(i % 251) - 100 + 1000 * static_cast<long>(frame));
}

void
WriteNifti(const std::string & path, const NiftiSpec & s)
{
  unsigned char h[352] = {};
  auto put = [&](std::size_t offset, const void * value, std::size_t bytes) {
    unsigned char tmp[8];
    std::memcpy(tmp, value, bytes);
    if (s.BigEndian)
      std::reverse(tmp, tmp + bytes);
    std::memcpy(h + offset, tmp, bytes);
  };
  auto putInt = [&](std::size_t o, int v) { put(o, &v, 4); };
  auto putShort = [&](std::size_t o, short v) { put(o, &v, 2); };
  auto putFloat = [&](std::size_t o, float v) { put(o, &v, 4); };
  const int frames = s.Size[3];
  putInt(0, 348);
  putShort(40, frames > 1 ? 4 : 3);
  for (int d = 0; d < 4; ++d)
    putShort(42 + 2 * d, s.Size[d]);
  for (int d = 4; d < 7; ++d)
    putShort(42 + 2 * d, 1);
  putShort(70, 4);  // DT_INT16
  putShort(72, 16); // bitpix
  putFloat(76, 1.f);
  for (int d = 0; d < 3; ++d)
    putFloat(80 + 4 * d, s.Spacing[d]);
  putFloat(92, 1.f);
  putFloat(108, 352.f);
  putFloat(112, s.Slope);
  putFloat(116, s.Intercept);
  h[123] = 2; // mm
  putShort(252, 0);
  putShort(254, 2); // sform_code aligned
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
      putFloat(280 + 16 * r + 4 * c, s.Rotation[r][c] * s.Spacing[c]);
    putFloat(280 + 16 * r + 12, s.Offset[r]);
  }
  std::memcpy(h + 344, "n+1\0", 4);
  std::string data(reinterpret_cast<char *>(h), sizeof(h));
  const std::size_t n = static_cast<std::size_t>(s.Size[0]) * s.Size[1] * s.Size[2];
  for (int f = 0; f < frames; ++f)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      short v = Raw(i, f);
      unsigned char b[2];
      std::memcpy(b, &v, 2);
      if (s.BigEndian)
        std::swap(b[0], b[1]);
      data.append(reinterpret_cast<char *>(b), 2);
    }
  }
  data.resize(data.size() - s.TruncateBytes);
  std::ofstream(path, std::ios::binary) << data;
}

NiftiSpec
ObliqueScaled()
{
  NiftiSpec s;
  const float a = 0.3f, c = std::cos(a), sn = std::sin(a);
  // Rotation about the anterior axis by 0.3 rad, then about superior by 0.2 rad.
  const float b = 0.2f, cb = std::cos(b), sb = std::sin(b);
  const float ry[3][3] = { { c, 0, sn }, { 0, 1, 0 }, { -sn, 0, c } };
  const float rz[3][3] = { { cb, -sb, 0 }, { sb, cb, 0 }, { 0, 0, 1 } };
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
    {
      s.Rotation[r][k] = 0;
      for (int m = 0; m < 3; ++m)
        s.Rotation[r][k] += rz[r][m] * ry[m][k];
    }
  s.Slope = 0.25f;
  s.Intercept = -7.5f;
  return s;
}

/** What ITK must make of a NIfTI sform: LPS = diag(-1,-1,1) RAS. */
void
ExpectGeometry(const VolumeType * v, const NiftiSpec & s)
{
  const double flip[3] = { -1, -1, 1 };
  for (int r = 0; r < 3; ++r)
  {
    EXPECT_EQ(v->GetLargestPossibleRegion().GetSize()[r], static_cast<unsigned long>(s.Size[r]));
    EXPECT_NEAR(v->GetSpacing()[r], s.Spacing[r], 1e-5);
    EXPECT_NEAR(v->GetOrigin()[r], flip[r] * s.Offset[r], 1e-4);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(v->GetDirection()(r, c), flip[r] * s.Rotation[r][c], 1e-5) << r << "," << c;
  }
}
} // namespace

TEST(VolumeReader, NiftiObliqueScaledRoundTripsGeometryAndScaledValues)
{
  const std::string dir = TempDir();
  const NiftiSpec s = ObliqueScaled();
  WriteNifti(dir + "/v.nii", s);
  const auto v = ReadVolume(dir + "/v.nii", ReadOptions());
  ExpectGeometry(v, s);
  const std::size_t n = v->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < n; i += 7)
    ASSERT_FLOAT_EQ(v->GetBufferPointer()[i], s.Slope * Raw(i, 0) + s.Intercept) << i;
  const VolumeHeader h = ReadVolumeHeader(dir + "/v.nii");
  EXPECT_EQ(h.Format, "NIfTI-1");
  EXPECT_EQ(h.Frames, 1u);
}

TEST(VolumeReader, BigEndianNiftiReadsTheSameValues)
{
  const std::string dir = TempDir();
  NiftiSpec s = ObliqueScaled();
  s.BigEndian = true;
  WriteNifti(dir + "/v.nii", s);
  const auto v = ReadVolume(dir + "/v.nii", ReadOptions());
  ExpectGeometry(v, s);
  for (std::size_t i = 0; i < v->GetLargestPossibleRegion().GetNumberOfPixels(); i += 5)
    ASSERT_FLOAT_EQ(v->GetBufferPointer()[i], s.Slope * Raw(i, 0) + s.Intercept) << i;
}

TEST(VolumeReader, FrameOptionSelectsOneFrameOfA4DFile)
{
  const std::string dir = TempDir();
  NiftiSpec s;
  s.Size[3] = 3;
  s.Slope = 2.f;
  s.Intercept = 1.f;
  WriteNifti(dir + "/v4.nii", s);
  EXPECT_EQ(ReadVolumeHeader(dir + "/v4.nii").Frames, 3u);
  for (uint64_t f : { 0, 2 })
  {
    ReadOptions o;
    o.Frame = f;
    const auto v = ReadVolume(dir + "/v4.nii", o);
    ExpectGeometry(v, s);
    for (std::size_t i = 0; i < v->GetLargestPossibleRegion().GetNumberOfPixels(); i += 3)
      ASSERT_FLOAT_EQ(v->GetBufferPointer()[i], 2.f * Raw(i, f) + 1.f) << "frame " << f << " voxel " << i;
  }
  ReadOptions bad;
  bad.Frame = 3;
  EXPECT_THROW(ReadVolume(dir + "/v4.nii", bad), UserError);
  bad.Frame = 1;
  WriteNifti(dir + "/v3.nii", NiftiSpec());
  EXPECT_THROW(ReadVolume(dir + "/v3.nii", bad), UserError);
}

TEST(VolumeReader, NiftiShorterThanItsHeaderIsRefused)
{
  const std::string dir = TempDir();
  NiftiSpec s;
  s.TruncateBytes = 10;
  WriteNifti(dir + "/short.nii", s);
  try
  {
    ReadVolume(dir + "/short.nii", ReadOptions());
    FAIL() << "expected a UserError";
  }
  catch (const UserError & e)
  {
    EXPECT_NE(std::string(e.what()).find("shorter than the header"), std::string::npos) << e.what();
  }
}

// A float64 volume is read as float: values within float's range are read, values beyond it are
// refused (they became Inf, which renders as empty: a black picture without a word). A float
// file keeps its infinities, which are documented as empty voxels.
TEST(VolumeReader, DoubleValuesBeyondFloatAreRefusedAndWithinItRead)
{
  const std::string dir = TempDir();
  auto write = [&](const std::string & name, const char * type, auto value) {
    std::ofstream f(dir + "/" + name, std::ios::binary);
    f << "NRRD0004\ntype: " << type << "\ndimension: 3\nsizes: 2 2 2\nspacings: 1 1 1\nencoding: raw\nendian: little\n\n";
    for (int i = 0; i < 8; ++i)
    {
      const auto v = i == 5 ? value : decltype(value)(1);
      f.write(reinterpret_cast<const char *>(&v), sizeof v);
    }
  };
  write("small.nrrd", "double", 1e30);
  write("huge.nrrd", "double", 1e300);
  write("inf.nrrd", "float", std::numeric_limits<float>::infinity());
  write("inf64.nrrd", "double", std::numeric_limits<double>::infinity()); // the file's own: kept
  EXPECT_FLOAT_EQ(ReadVolume(dir + "/small.nrrd", ReadOptions())->GetBufferPointer()[5], 1e30f);
  EXPECT_TRUE(std::isinf(ReadVolume(dir + "/inf.nrrd", ReadOptions())->GetBufferPointer()[5]));
  EXPECT_TRUE(std::isinf(ReadVolume(dir + "/inf64.nrrd", ReadOptions())->GetBufferPointer()[5]));
  try
  {
    ReadVolume(dir + "/huge.nrrd", ReadOptions());
    FAIL() << "expected a UserError";
  }
  catch (const UserError & e)
  {
    EXPECT_NE(std::string(e.what()).find("1 float64 voxel(s) beyond the range of float"), std::string::npos) << e.what();
  }
}

TEST(VolumeReader, MemorySizesParseWithBinaryUnits)
{
  EXPECT_EQ(ParseMemorySize("8G", "--m"), uint64_t{ 8 } << 30);
  EXPECT_EQ(ParseMemorySize("512M", "--m"), uint64_t{ 512 } << 20);
  EXPECT_EQ(ParseMemorySize("1.5KiB", "--m"), uint64_t{ 1536 });
  EXPECT_EQ(ParseMemorySize("1000", "--m"), uint64_t{ 1000 });
  EXPECT_THROW(ParseMemorySize("lots", "--m"), UserError);
  EXPECT_THROW(ParseMemorySize("0", "--m"), UserError);
  EXPECT_THROW(ParseMemorySize("8X", "--m"), UserError);
}

namespace
{
using DicomSliceType = itk::Image<short, 2>;
using DicomVolumeType = itk::Image<short, 3>;

/** A synthetic CT-like volume written as a DICOM series (one file per slice), following ITK's
 * ImageReadDicomSeriesWrite example: each slice carries its own position and orientation. */
DicomVolumeType::Pointer
WriteDicomSeries(const std::string & dir, const std::string & seriesUID, const std::string & prefix)
{
  auto v = DicomVolumeType::New();
  DicomVolumeType::RegionType region;
  region.SetSize({ { 8, 7, 5 } });
  v->SetRegions(region);
  const double spacing[3] = { 0.9, 0.8, 2.5 };
  v->SetSpacing(spacing);
  DicomVolumeType::PointType origin;
  origin[0] = -12.5, origin[1] = 40.25, origin[2] = -3.0;
  v->SetOrigin(origin);
  DicomVolumeType::DirectionType d;
  const double c = std::cos(0.25), s = std::sin(0.25);
  d(0, 0) = c, d(0, 1) = -s, d(0, 2) = 0;
  d(1, 0) = s, d(1, 1) = c, d(1, 2) = 0;
  d(2, 0) = 0, d(2, 1) = 0, d(2, 2) = 1;
  v->SetDirection(d);
  v->Allocate();
  for (std::size_t i = 0; i < region.GetNumberOfPixels(); ++i)
    v->GetBufferPointer()[i] = static_cast<short>(i * 3 % 700);

  auto io = itk::GDCMImageIO::New();
  io->KeepOriginalUIDOn();
  auto names = itk::NumericSeriesFileNames::New();
  names->SetSeriesFormat(dir + "/" + prefix + "%03d.dcm");
  names->SetStartIndex(1);
  names->SetEndIndex(5);
  std::vector<itk::MetaDataDictionary *> dictionaries;
  std::vector<std::unique_ptr<itk::MetaDataDictionary>> owned;
  for (unsigned int k = 0; k < 5; ++k)
  {
    owned.emplace_back(new itk::MetaDataDictionary);
    auto & dict = *owned.back();
    DicomVolumeType::IndexType index{ { 0, 0, static_cast<long>(k) } };
    DicomVolumeType::PointType p;
    v->TransformIndexToPhysicalPoint(index, p);
    std::ostringstream pos, orient, sp;
    pos.precision(10);
    orient.precision(10);
    pos << p[0] << "\\" << p[1] << "\\" << p[2];
    orient << d(0, 0) << "\\" << d(1, 0) << "\\" << d(2, 0) << "\\" << d(0, 1) << "\\" << d(1, 1) << "\\" << d(2, 1);
    sp << spacing[1] << "\\" << spacing[0];
    itk::EncapsulateMetaData<std::string>(dict, "0008|0060", "CT");
    itk::EncapsulateMetaData<std::string>(dict, "0008|0016", "1.2.840.10008.5.1.4.1.1.2");
    itk::EncapsulateMetaData<std::string>(dict, "0008|0018", seriesUID + "." + std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(dict, "0020|000d", "1.2.826.0.1.3680043.2.1125.1");
    itk::EncapsulateMetaData<std::string>(dict, "0020|000e", seriesUID);
    itk::EncapsulateMetaData<std::string>(dict, "0020|0052", "1.2.826.0.1.3680043.2.1125.3");
    itk::EncapsulateMetaData<std::string>(dict, "0020|0013", std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(dict, "0020|0032", pos.str());
    itk::EncapsulateMetaData<std::string>(dict, "0020|0037", orient.str());
    itk::EncapsulateMetaData<std::string>(dict, "0028|0030", sp.str());
    itk::EncapsulateMetaData<std::string>(dict, "0018|0050", std::to_string(spacing[2]));
    itk::EncapsulateMetaData<std::string>(dict, "0028|1053", "1");
    itk::EncapsulateMetaData<std::string>(dict, "0028|1052", "0");
    dictionaries.push_back(&dict);
  }
  auto writer = itk::ImageSeriesWriter<DicomVolumeType, DicomSliceType>::New();
  writer->SetInput(v);
  writer->SetImageIO(io);
  writer->SetFileNames(names->GetFileNames());
  writer->SetMetaDataDictionaryArray(&dictionaries);
  writer->Update();
  return v;
}
} // namespace

TEST(VolumeReader, DicomSeriesDirectoryReadsBackWithItsGeometry)
{
  const std::string dir = TempDir();
  const auto v = WriteDicomSeries(dir, "1.2.826.0.1.3680043.2.1125.7", "s");
  const auto w = ReadVolume(dir, ReadOptions());
  ASSERT_EQ(w->GetLargestPossibleRegion().GetSize(), v->GetLargestPossibleRegion().GetSize());
  for (int r = 0; r < 3; ++r)
  {
    EXPECT_NEAR(w->GetSpacing()[r], v->GetSpacing()[r], 1e-4);
    EXPECT_NEAR(w->GetOrigin()[r], v->GetOrigin()[r], 1e-3);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(w->GetDirection()(r, c), v->GetDirection()(r, c), 1e-5);
  }
  for (std::size_t i = 0; i < v->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
    ASSERT_FLOAT_EQ(w->GetBufferPointer()[i], v->GetBufferPointer()[i]) << i;
  const VolumeHeader h = ReadVolumeHeader(dir);
  EXPECT_EQ(h.Format, "DICOM");
  EXPECT_EQ(h.DicomFiles, 5u);
}

TEST(VolumeReader, DirectoryWithTwoSeriesNeedsSeriesAndListsThem)
{
  const std::string dir = TempDir();
  WriteDicomSeries(dir, "1.2.826.0.1.3680043.2.1125.11", "a");
  WriteDicomSeries(dir, "1.2.826.0.1.3680043.2.1125.12", "b");
  const auto uids = ListDicomSeries(dir);
  ASSERT_EQ(uids.size(), 2u);
  try
  {
    ReadVolume(dir, ReadOptions());
    FAIL() << "expected a UserError";
  }
  catch (const UserError & e)
  {
    EXPECT_NE(std::string(e.what()).find(uids[0]), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(uids[1]), std::string::npos) << e.what();
  }
  ReadOptions o;
  o.Series = "1.2.826.0.1.3680043.2.1125.12";
  EXPECT_EQ(ReadVolumeHeader(dir, o).DicomFiles, 5u);
  EXPECT_EQ(ReadVolume(dir, o)->GetLargestPossibleRegion().GetSize()[2], 5u);
  o.Series = "9.9.9";
  EXPECT_THROW(ReadVolume(dir, o), UserError);
}

TEST(VolumeReader, EmptyDirectoryIsNotADicomSeries)
{
  EXPECT_THROW(ReadVolume(TempDir(), ReadOptions()), UserError);
}
