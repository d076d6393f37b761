// depvr's NIfTI-1, NIfTI-2 and Analyze 7.5 reader against the formats' specifications (nifti1.h,
// nifti2.h, the Analyze 7.5 / SPM2 header) and nibabel's documented rules (DESIGN.md 5,
// docs/conventions.md): every file here is written byte by byte from the specification, and every
// expected geometry and value is computed from the formulas, not by the reader.
#include "depvrVolumeIO.h"
#include "depvrImageTypes.h"
#include "gtest/gtest.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include <unistd.h>
#include <zlib.h>

using namespace depvr;

namespace
{
std::string
TempDir()
{
  char pattern[] = "/tmp/depvrNiftiXXXXXX";
  return ::mkdtemp(pattern);
}

enum class Kind
{
  Analyze,
  Nifti1,
  Nifti2
};

/** The header fields a test sets; written in the layout of its Kind. */
struct Spec
{
  Kind Format = Kind::Nifti1;
  bool BigEndian = false;
  std::vector<int64_t> Dims = { 4, 3, 2 };
  int DataType = 4; // int16
  std::array<double, 8> Pixdim = { { 1, 1, 2, 3, 1, 1, 1, 1 } }; // qfac, then voxel sizes
  double Slope = 0, Inter = 0;
  int QformCode = 0, SformCode = 0;
  std::array<double, 3> Quatern = { { 0, 0, 0 } }, QOffset = { { 0, 0, 0 } };
  std::array<double, 12> Srow = { { 0 } };
  std::array<int16_t, 3> Origin = { { 0, 0, 0 } }; // Analyze hist.originator
  int32_t GlMax = 0, GlMin = 0;
  float CalMax = 0, CalMin = 0;
  int Intent = 0;
};

unsigned int
TypeBytes(int code)
{
  switch (code)
  {
    case 2:
    case 256: return 1;
    case 4:
    case 512: return 2;
    case 8:
    case 768:
    case 16: return 4;
    default: return 8;
  }
}

class Bytes
{
public:
  Bytes(std::size_t n, bool big)
    : m_Data(n, '\0')
    , m_Big(big)
  {}
  template <typename T>
  void
  Put(std::size_t at, T v)
  {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (m_Big)
      std::reverse(b, b + sizeof(T));
    std::memcpy(&m_Data[at], b, sizeof(T));
  }
  std::string m_Data;

private:
  bool m_Big;
};

/** The header (with the 4-byte extension flag of a NIfTI single file) and vox_offset. */
std::string
Header(const Spec & s, bool single, std::size_t & offset)
{
  if (s.Format == Kind::Nifti2)
  {
    Bytes h(544, s.BigEndian);
    h.Put<int32_t>(0, 540);
    std::memcpy(&h.m_Data[4], single ? "n+2\0\r\n\032\n" : "ni2\0\r\n\032\n", 8);
    h.Put<int16_t>(12, static_cast<int16_t>(s.DataType));
    h.Put<int16_t>(14, static_cast<int16_t>(8 * TypeBytes(s.DataType)));
    h.Put<int64_t>(16, static_cast<int64_t>(s.Dims.size()));
    for (std::size_t d = 0; d < 7; ++d)
      h.Put<int64_t>(24 + 8 * d, d < s.Dims.size() ? s.Dims[d] : 1);
    for (int d = 0; d < 8; ++d)
      h.Put<double>(104 + 8 * d, s.Pixdim[d]);
    offset = single ? 544 : 0;
    h.Put<int64_t>(168, static_cast<int64_t>(offset));
    h.Put<double>(176, s.Slope);
    h.Put<double>(184, s.Inter);
    h.Put<int32_t>(344, s.QformCode);
    h.Put<int32_t>(348, s.SformCode);
    for (int i = 0; i < 3; ++i)
    {
      h.Put<double>(352 + 8 * i, s.Quatern[i]);
      h.Put<double>(376 + 8 * i, s.QOffset[i]);
    }
    for (int i = 0; i < 12; ++i)
      h.Put<double>(400 + 8 * i, s.Srow[i]);
    h.Put<int32_t>(504, s.Intent);
    return single ? h.m_Data : h.m_Data.substr(0, 540);
  }
  Bytes h(352, s.BigEndian);
  h.Put<int32_t>(0, 348);
  h.Put<int16_t>(40, static_cast<int16_t>(s.Dims.size()));
  for (std::size_t d = 0; d < 7; ++d)
    h.Put<int16_t>(42 + 2 * d, static_cast<int16_t>(d < s.Dims.size() ? s.Dims[d] : 1));
  h.Put<int16_t>(70, static_cast<int16_t>(s.DataType));
  h.Put<int16_t>(72, static_cast<int16_t>(8 * TypeBytes(s.DataType)));
  for (int d = 0; d < 8; ++d)
    h.Put<float>(76 + 4 * d, static_cast<float>(s.Pixdim[d]));
  offset = single ? 352 : 0;
  h.Put<float>(108, static_cast<float>(offset));
  h.Put<float>(112, static_cast<float>(s.Slope)); // Analyze: funused1
  h.Put<float>(116, static_cast<float>(s.Inter)); // Analyze: funused2
  h.Put<float>(124, s.CalMax);
  h.Put<float>(128, s.CalMin);
  h.Put<int32_t>(140, s.GlMax);
  h.Put<int32_t>(144, s.GlMin);
  if (s.Format == Kind::Analyze)
  {
    for (int i = 0; i < 3; ++i)
      h.Put<int16_t>(253 + 2 * i, s.Origin[i]);
    return h.m_Data.substr(0, 348);
  }
  h.Put<int16_t>(68, static_cast<int16_t>(s.Intent));
  h.Put<int16_t>(252, static_cast<int16_t>(s.QformCode));
  h.Put<int16_t>(254, static_cast<int16_t>(s.SformCode));
  for (int i = 0; i < 3; ++i)
  {
    h.Put<float>(256 + 4 * i, static_cast<float>(s.Quatern[i]));
    h.Put<float>(268 + 4 * i, static_cast<float>(s.QOffset[i]));
  }
  for (int i = 0; i < 12; ++i)
    h.Put<float>(280 + 4 * i, static_cast<float>(s.Srow[i]));
  std::memcpy(&h.m_Data[344], single ? "n+1\0" : "ni1\0", 4);
  return single ? h.m_Data : h.m_Data.substr(0, 348);
}

std::string
Voxels(const Spec & s, const std::vector<double> & values)
{
  const unsigned int n = TypeBytes(s.DataType);
  Bytes b(values.size() * n, s.BigEndian);
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    const double v = values[i];
    switch (s.DataType)
    {
      case 2: b.Put<uint8_t>(i * n, static_cast<uint8_t>(v)); break;
      case 256: b.Put<int8_t>(i * n, static_cast<int8_t>(v)); break;
      case 4: b.Put<int16_t>(i * n, static_cast<int16_t>(v)); break;
      case 512: b.Put<uint16_t>(i * n, static_cast<uint16_t>(v)); break;
      case 8: b.Put<int32_t>(i * n, static_cast<int32_t>(v)); break;
      case 768: b.Put<uint32_t>(i * n, static_cast<uint32_t>(v)); break;
      case 1024: b.Put<int64_t>(i * n, static_cast<int64_t>(v)); break;
      case 1280: b.Put<uint64_t>(i * n, static_cast<uint64_t>(v)); break;
      case 16: b.Put<float>(i * n, static_cast<float>(v)); break;
      default: b.Put<double>(i * n, v); break;
    }
  }
  return b.m_Data;
}

void
WriteFile(const std::string & path, const std::string & bytes, bool gz = false)
{
  if (gz)
  {
    gzFile f = ::gzopen(path.c_str(), "wb6");
    ::gzwrite(f, bytes.data(), static_cast<unsigned>(bytes.size()));
    ::gzclose(f);
    return;
  }
  std::ofstream(path, std::ios::binary) << bytes;
}

std::size_t
Count(const Spec & s)
{
  std::size_t n = 1;
  for (int64_t d : s.Dims)
    n *= static_cast<std::size_t>(d);
  return n;
}

/** raw[i] = i % 97 - 20: negative, positive, and different at every voxel of a small grid. */
std::vector<double>
Ramp(const Spec & s)
{
  std::vector<double> v(Count(s));
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    const bool unsigned_ = s.DataType == 2 || s.DataType == 512 || s.DataType == 768 || s.DataType == 1280;
    v[i] = static_cast<double>(i % 97) - (unsigned_ ? 0 : 20);
  }
  return v;
}

/** name.nii (or .nii.gz), or name.hdr + name.img (+ .gz). Returns the path to read. */
std::string
Write(const std::string & dir, const std::string & name, const Spec & s, const std::vector<double> & values,
      bool pair = false, bool gz = false)
{
  std::size_t offset = 0;
  const bool single = !pair && s.Format != Kind::Analyze;
  const std::string header = Header(s, single, offset);
  if (single)
  {
    const std::string path = dir + "/" + name + (gz ? ".nii.gz" : ".nii");
    WriteFile(path, header + Voxels(s, values), gz);
    return path;
  }
  WriteFile(dir + "/" + name + ".hdr", header);
  WriteFile(dir + "/" + name + (gz ? ".img.gz" : ".img"), Voxels(s, values), gz);
  return dir + "/" + name + ".hdr";
}

/** The LPS geometry ITK must hold for a RAS affine (columns = index axes). */
void
ExpectAffine(const VolumeType * v, const double ras[3][4], double tolerance = 1e-5)
{
  const double flip[3] = { -1, -1, 1 };
  for (int c = 0; c < 3; ++c)
  {
    const double length = std::sqrt(ras[0][c] * ras[0][c] + ras[1][c] * ras[1][c] + ras[2][c] * ras[2][c]);
    EXPECT_NEAR(v->GetSpacing()[c], length, tolerance) << "axis " << c;
    EXPECT_NEAR(v->GetOrigin()[c], flip[c] * ras[c][3], tolerance) << "axis " << c;
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(v->GetDirection()(r, c), flip[r] * ras[r][c] / length, tolerance) << r << "," << c;
  }
}

std::string
ErrorOf(const std::string & path)
{
  try
  {
    ReadVolume(path, ReadOptions());
  }
  catch (const UserError & e)
  {
    return e.what();
  }
  return "(read without error)";
}

Spec
WithSform(Kind kind = Kind::Nifti1)
{
  Spec s;
  s.Format = kind;
  s.SformCode = 2;
  // 30 degrees about superior, voxel sizes 1, 2, 3, then a translation.
  const double c = std::cos(M_PI / 6), n = std::sin(M_PI / 6);
  s.Srow = { { 1 * c, -2 * n, 0, -10, 1 * n, 2 * c, 0, 20, 0, 0, 3, -30 } };
  return s;
}

void
SformMatrix(const Spec & s, double m[3][4])
{
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      m[r][c] = s.Srow[4 * r + c];
}
} // namespace

TEST(NiftiReader, SformIsUsedWhenItsCodeIsPositiveWhateverTheQform)
{
  const std::string dir = TempDir();
  Spec s = WithSform();
  s.QformCode = 1; // a qform 50 mm away: nibabel, FSL and SPM take the sform (ITK 5.2 took the qform)
  s.QOffset = { { 40, 20, -30 } };
  const std::string path = Write(dir, "v", s, Ramp(s));
  double m[3][4];
  SformMatrix(s, m);
  ExpectAffine(ReadVolume(path, ReadOptions()), m);
  const VolumeHeader h = ReadVolumeHeader(path);
  EXPECT_EQ(h.Format, "NIfTI-1");
  EXPECT_EQ(h.SformCode, 2);
  EXPECT_EQ(h.QformCode, 1);
  EXPECT_EQ(h.AffineFrom, "sform");
  // Voxel 0: sform (-10, 20, -30), qform (40, 20, -30): 50 mm, 50 of the 1 mm voxels (more at
  // the other corners, where the rotation adds to it).
  EXPECT_GE(h.SformQformDifferenceMM, 50.0 - 1e-3);
  EXPECT_GE(h.SformQformDifferenceVoxels, 50.0 - 1e-3);
  // The same transform as a qform: they agree to float precision.
  s.Quatern = { { 0, 0, std::sin(M_PI / 12) } };
  s.QOffset = { { -10, 20, -30 } };
  const VolumeHeader same = ReadVolumeHeader(Write(dir, "same", s, Ramp(s)));
  EXPECT_LT(same.SformQformDifferenceMM, 1e-4);
  EXPECT_LT(same.SformQformDifferenceVoxels, 1e-4);
}

TEST(NiftiReader, QformIsUsedWhenTheSformCodeIsZero)
{
  const std::string dir = TempDir();
  Spec s = WithSform();
  s.SformCode = 0; // ignored, however it reads
  s.QformCode = 1;
  const double angle = 0.5; // about superior: quaternion (cos a/2, 0, 0, sin a/2)
  s.Quatern = { { 0, 0, std::sin(angle / 2) } };
  s.QOffset = { { 5, -6, 7 } };
  s.Pixdim[0] = -1; // qfac: the third axis reversed
  const std::string path = Write(dir, "v", s, Ramp(s));
  const double c = std::cos(angle), n = std::sin(angle);
  const double m[3][4] = { { 1 * c, -2 * n, 0, 5 }, { 1 * n, 2 * c, 0, -6 }, { 0, 0, -3, 7 } };
  ExpectAffine(ReadVolume(path, ReadOptions()), m);
  const VolumeHeader h = ReadVolumeHeader(path);
  EXPECT_EQ(h.AffineFrom, "qform");
  EXPECT_TRUE(std::isnan(h.SformQformDifferenceMM));
}

TEST(NiftiReader, NoCodesGiveTheCentredXFlippedBaseAffine)
{
  const std::string dir = TempDir();
  Spec s = WithSform();
  s.SformCode = 0;
  s.Pixdim[2] = -2; // nibabel reads |pixdim|
  const std::string path = Write(dir, "v", s, Ramp(s));
  // nibabel's shape_zoom_affine: diag(-1, 2, 3), translation -(dim - 1) / 2 * zoom.
  const double m[3][4] = { { -1, 0, 0, 1.5 }, { 0, 2, 0, -2 }, { 0, 0, 3, -1.5 } };
  ExpectAffine(ReadVolume(path, ReadOptions()), m);
  EXPECT_EQ(ReadVolumeHeader(path).AffineFrom, "base");
}

TEST(NiftiReader, Nifti2SingleFilesAndPairsRead)
{
  const std::string dir = TempDir();
  Spec s = WithSform(Kind::Nifti2);
  s.DataType = 64; // float64
  s.Slope = 0.5;
  s.Inter = 100;
  s.BigEndian = true;
  const std::vector<double> raw = Ramp(s);
  double m[3][4];
  SformMatrix(s, m);
  const std::vector<std::string> paths{ Write(dir, "single", s, raw), Write(dir, "gz", s, raw, false, true),
                                        Write(dir, "pair", s, raw, true),
                                        Write(dir, "pairgz", s, raw, true, true) };
  for (const std::string & path : paths)
  {
    SCOPED_TRACE(path);
    const auto v = ReadVolume(path, ReadOptions());
    ExpectAffine(v, m);
    ASSERT_EQ(v->GetLargestPossibleRegion().GetNumberOfPixels(), raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i)
      ASSERT_FLOAT_EQ(v->GetBufferPointer()[i], static_cast<float>(0.5 * raw[i] + 100)) << i;
    EXPECT_EQ(ReadVolumeHeader(path).Format, "NIfTI-2");
  }
  // The pair named by its .img reads the same.
  EXPECT_FLOAT_EQ(ReadVolume(dir + "/pair.img", ReadOptions())->GetBufferPointer()[5],
                  static_cast<float>(0.5 * raw[5] + 100));
}

TEST(NiftiReader, NaNAndInfiniteVoxelsAreKeptScaledOrNot)
{
  const std::string dir = TempDir();
  Spec s = WithSform();
  s.DataType = 16;
  std::vector<double> raw = Ramp(s);
  raw[3] = std::numeric_limits<double>::quiet_NaN();
  raw[7] = std::numeric_limits<double>::infinity();
  for (double slope : { 0.0, 2.0 }) // 0: no scaling
  {
    s.Slope = slope;
    s.Inter = slope == 0 ? 0 : -1;
    const auto v = ReadVolume(Write(dir, "nan" + std::to_string(slope), s, raw), ReadOptions());
    const float * d = v->GetBufferPointer();
    EXPECT_TRUE(std::isnan(d[3])) << "slope " << slope; // ITK's reader made it 0
    EXPECT_TRUE(std::isinf(d[7]) && d[7] > 0) << "slope " << slope;
    EXPECT_FLOAT_EQ(d[4], static_cast<float>(slope == 0 ? raw[4] : 2 * raw[4] - 1));
    EXPECT_EQ(std::count_if(d, d + raw.size(), [](float x) { return std::isnan(x); }), 1);
  }
}

TEST(NiftiReader, ScaledValuesAreComputedInDouble)
{
  const std::string dir = TempDir();
  Spec s = WithSform();
  s.DataType = 8; // int32
  s.Slope = 1e-3;
  s.Inter = 16777217.0f; // 2^24 + 1 is not a float; the sum is rounded once
  const std::vector<double> raw = { 1000, 2000, -3000, 0, 123456, 7, 8, 9, 10, 11, 12, 13,
                                    14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25 };
  const auto v = ReadVolume(Write(dir, "v", s, raw), ReadOptions());
  for (std::size_t i = 0; i < raw.size(); ++i)
  {
    const double slope = static_cast<float>(1e-3), intercept = 16777217.0f; // as stored
    EXPECT_EQ(v->GetBufferPointer()[i], static_cast<float>(raw[i] * slope + intercept)) << i;
  }
}

TEST(NiftiReader, EveryIntegerAndFloatTypeReadsExactly)
{
  const std::string dir = TempDir();
  for (int type : { 2, 256, 4, 512, 8, 768, 1024, 1280, 16, 64 })
  {
    for (bool big : { false, true })
    {
      Spec s = WithSform();
      s.DataType = type;
      s.BigEndian = big;
      const std::vector<double> raw = Ramp(s);
      const std::string name = "t" + std::to_string(type) + (big ? "b" : "l");
      const auto v = ReadVolume(Write(dir, name, s, raw), ReadOptions());
      for (std::size_t i = 0; i < raw.size(); ++i)
        ASSERT_EQ(v->GetBufferPointer()[i], static_cast<float>(raw[i])) << name << " voxel " << i;
    }
  }
}

TEST(NiftiReader, FramesOfA4DGzipFileAndATrailingSingletonAxis)
{
  const std::string dir = TempDir();
  Spec s = WithSform();
  s.Dims = { 4, 3, 2, 3 };
  const std::vector<double> raw = Ramp(s);
  const std::string path = Write(dir, "v4", s, raw, false, true);
  EXPECT_EQ(ReadVolumeHeader(path).Frames, 3u);
  ReadOptions o;
  o.Frame = 2;
  const auto v = ReadVolume(path, o);
  for (std::size_t i = 0; i < 24; ++i)
    ASSERT_EQ(v->GetBufferPointer()[i], static_cast<float>(raw[48 + i])) << i;
  s.Dims = { 4, 3, 2, 1 }; // (4, 3, 2, 1), as SPM writes: a 3D volume
  const VolumeHeader h = ReadVolumeHeader(Write(dir, "v31", s, Ramp(s)));
  EXPECT_EQ(h.Dimensions, 3u);
  EXPECT_EQ(h.Frames, 1u);
}

TEST(NiftiReader, TruncatedGzipDataIsRefusedAsShortWhicheverFrameIsRead)
{
  const std::string dir = TempDir();
  Spec s = WithSform();
  s.Dims = { 4, 3, 2, 3 };
  std::size_t offset = 0;
  const std::string bytes = Header(s, true, offset) + Voxels(s, Ramp(s));
  WriteFile(dir + "/cut.nii.gz", bytes.substr(0, bytes.size() - 10), true);
  for (uint64_t frame : { 0, 2 })
  {
    ReadOptions o;
    o.Frame = frame;
    try
    {
      ReadVolume(dir + "/cut.nii.gz", o);
      FAIL() << "expected a UserError";
    }
    catch (const UserError & e)
    {
      EXPECT_NE(std::string(e.what()).find("shorter than the header claims"), std::string::npos) << e.what();
    }
  }
}

TEST(NiftiReader, AnalyzeUsesTheSpmOriginAndFlipsX)
{
  const std::string dir = TempDir();
  Spec s;
  s.Format = Kind::Analyze;
  s.Origin = { { 2, 3, 1 } }; // 1-based voxel of the world's origin
  const std::string path = Write(dir, "a", s, Ramp(s));
  // spm99analyze get_origin_affine: diag(-1, 2, 3), translation -(origin - 1) * zoom.
  const double m[3][4] = { { -1, 0, 0, 1 }, { 0, 2, 0, -4 }, { 0, 0, 3, 0 } };
  ExpectAffine(ReadVolume(path, ReadOptions()), m);
  const VolumeHeader h = ReadVolumeHeader(path);
  EXPECT_EQ(h.Format, "Analyze 7.5");
  EXPECT_EQ(h.AffineFrom, "spm-origin");
  EXPECT_EQ(h.SformCode, -1);
  // An origin outside (-dim, 2 dim), or none: the centre.
  using Origin = std::array<int16_t, 3>;
  for (Origin origin : { Origin{ { 0, 0, 0 } }, Origin{ { 2, 6, 1 } } })
  {
    s.Origin = origin;
    const std::string p = Write(dir, "c", s, Ramp(s));
    const double centre[3][4] = { { -1, 0, 0, 1.5 }, { 0, 2, 0, -2 }, { 0, 0, 3, -1.5 } };
    ExpectAffine(ReadVolume(p, ReadOptions()), centre);
    EXPECT_EQ(ReadVolumeHeader(p).AffineFrom, "image-centre");
  }
}

TEST(NiftiReader, AnalyzeScalesByFunused1ElseByGlAndCal)
{
  const std::string dir = TempDir();
  Spec s;
  s.Format = Kind::Analyze;
  s.BigEndian = true;
  s.Slope = 0.25; // funused1
  s.Inter = std::numeric_limits<double>::quiet_NaN(); // funused2 not finite: 0
  s.GlMin = 0, s.GlMax = 100, s.CalMin = -50, s.CalMax = 50; // ignored while funused1 is valid
  const std::vector<double> raw = Ramp(s);
  auto v = ReadVolume(Write(dir, "f", s, raw), ReadOptions());
  for (std::size_t i = 0; i < raw.size(); ++i)
    ASSERT_FLOAT_EQ(v->GetBufferPointer()[i], static_cast<float>(0.25 * raw[i])) << i;
  s.Slope = 0; // then (cal_max - cal_min) / (glmax - glmin), cal_min - slope * glmin
  s.GlMin = 10, s.GlMax = 110, s.CalMin = 0.2f, s.CalMax = 0.8f;
  v = ReadVolume(Write(dir, "g", s, raw), ReadOptions());
  const double slope = static_cast<double>(0.8f - 0.2f) / 100.0, inter = 0.2f - slope * 10;
  for (std::size_t i = 0; i < raw.size(); ++i)
    ASSERT_FLOAT_EQ(v->GetBufferPointer()[i], static_cast<float>(slope * raw[i] + inter)) << i;
  EXPECT_EQ(ReadVolumeHeader(dir + "/g.hdr").ScalingFrom, "glmax/cal_max");
  s.GlMax = s.GlMin; // neither: the stored values
  v = ReadVolume(Write(dir, "n", s, raw), ReadOptions());
  EXPECT_EQ(v->GetBufferPointer()[5], static_cast<float>(raw[5]));
}

TEST(NiftiReader, ShearedAffinesAreRefusedWithAReason)
{
  const std::string dir = TempDir();
  Spec s = WithSform();
  s.Srow = { { 1, 0.3, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 } }; // the second axis leans 17 degrees on the first
  const std::string e = ErrorOf(Write(dir, "shear", s, Ramp(s)));
  EXPECT_NE(e.find("sform is sheared"), std::string::npos) << e;
}

TEST(NiftiReader, CiftiVectorsAndUnsupportedTypesAreRefusedInOneLine)
{
  const std::string dir = TempDir();
  Spec cifti = WithSform(Kind::Nifti2);
  cifti.Intent = 3001; // NIFTI_INTENT_CONNECTIVITY_DENSE
  cifti.Dims = { 1, 1, 1, 1, 10, 10 };
  EXPECT_NE(ErrorOf(Write(dir, "c", cifti, Ramp(cifti))).find("CIFTI-2"), std::string::npos);
  Spec vector = WithSform();
  vector.Dims = { 4, 3, 2, 1, 3 };
  EXPECT_NE(ErrorOf(Write(dir, "v", vector, Ramp(vector))).find("5 dimensions"), std::string::npos);
  Spec complex = WithSform();
  complex.DataType = 32;
  std::size_t offset = 0;
  WriteFile(dir + "/z.nii", Header(complex, true, offset) + std::string(24 * 8, '\0'));
  EXPECT_NE(ErrorOf(dir + "/z.nii").find("complex64"), std::string::npos);
  for (const std::string & e : { ErrorOf(dir + "/c.nii"), ErrorOf(dir + "/v.nii"), ErrorOf(dir + "/z.nii") })
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(NiftiReader, AQformWithAnImpossibleQuaternionIsRefusedOnlyWhenUsed)
{
  const std::string dir = TempDir();
  Spec s = WithSform();
  s.QformCode = 1;
  s.Quatern = { { 0.8, 0.8, 0 } }; // b^2 + c^2 > 1
  const std::string path = Write(dir, "q", s, Ramp(s));
  EXPECT_EQ(ReadVolumeHeader(path).AffineFrom, "sform");
  s.SformCode = 0;
  EXPECT_NE(ErrorOf(Write(dir, "q0", s, Ramp(s))).find("unit quaternion"), std::string::npos);
}

// Files depvr writes (ITK's NIfTI writer: register --resampled, simulate-pet, float maps) read
// back with the geometry and values written, the 2D maps as one slice.
TEST(NiftiReader, MapsWrittenByDepvrReadBack)
{
  const std::string dir = TempDir();
  auto map = FloatImageType::New();
  FloatImageType::RegionType region;
  region.SetSize({ { 5, 4 } });
  map->SetRegions(region);
  FloatImageType::SpacingType spacing;
  spacing[0] = 0.5, spacing[1] = 2.0;
  map->SetSpacing(spacing);
  map->Allocate();
  for (std::size_t i = 0; i < 20; ++i)
    map->GetBufferPointer()[i] = i == 3 ? std::nanf("") : static_cast<float>(i) - 4.5f;
  {
    AtomicOutputs out;
    out.Write(map.GetPointer(), dir + "/depth.nii.gz");
    out.Commit();
  }
  const auto v = ReadVolume(dir + "/depth.nii.gz", ReadOptions());
  EXPECT_EQ(v->GetLargestPossibleRegion().GetSize()[0], 5u);
  EXPECT_EQ(v->GetLargestPossibleRegion().GetSize()[1], 4u);
  EXPECT_EQ(v->GetLargestPossibleRegion().GetSize()[2], 1u);
  EXPECT_NEAR(v->GetSpacing()[0], 0.5, 1e-6);
  EXPECT_NEAR(v->GetSpacing()[1], 2.0, 1e-6);
  for (std::size_t i = 0; i < 20; ++i)
  {
    if (i == 3)
      EXPECT_TRUE(std::isnan(v->GetBufferPointer()[i])); // NaN where no termination, kept
    else
      EXPECT_EQ(v->GetBufferPointer()[i], map->GetBufferPointer()[i]) << i;
  }
}

// A small stand-in for the ReadVolume fuzz target (clang only): header bytes of the three formats
// changed at random are read or refused with a UserError of one line, never anything else.
TEST(NiftiReader, RandomlyCorruptedHeadersAreReadOrRefusedInOneLine)
{
  const std::string dir = TempDir();
  std::mt19937 random(20);
  int read = 0, refused = 0;
  for (Kind kind : { Kind::Nifti1, Kind::Nifti2, Kind::Analyze })
  {
    Spec s = WithSform(kind == Kind::Analyze ? Kind::Nifti1 : kind);
    s.Format = kind;
    s.QformCode = 1;
    std::size_t offset = 0;
    const bool single = kind != Kind::Analyze;
    const std::string header = Header(s, single, offset), data = Voxels(s, Ramp(s));
    const std::size_t headerBytes = kind == Kind::Nifti2 ? 540 : 348;
    for (int trial = 0; trial < 300; ++trial)
    {
      std::string h = header;
      const int changes = 1 + static_cast<int>(random() % 4);
      for (int c = 0; c < changes; ++c)
        h[random() % headerBytes] = static_cast<char>(random() % 256);
      const std::string path = dir + (single ? "/f.nii" : "/f.hdr");
      if (single)
        WriteFile(path, h + data);
      else
      {
        WriteFile(path, h);
        WriteFile(dir + "/f.img", data);
      }
      ReadOptions o;
      o.MemoryLimitBytes = uint64_t{ 64 } << 20;
      try
      {
        ReadVolumeHeader(path);
        ReadVolume(path, o);
        ++read;
      }
      catch (const UserError & e)
      {
        ASSERT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        ++refused;
      }
    }
  }
  EXPECT_GT(read, 0);
  EXPECT_GT(refused, 0);
}
