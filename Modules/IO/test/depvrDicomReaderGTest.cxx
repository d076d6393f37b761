// The DICOM reader (depvrDicomSeries.cxx, depvrDicomGeometry.cxx, depvrDicomFile.cxx) on files
// written here byte by byte, so that every expected value follows from the DICOM standard and
// pydicom's rules (stored value x slope + intercept, x dose grid scaling), not from GDCM; and the
// child process that isolates GDCM (depvrChildProcess.h).
#include "depvrChildProcess.h"
#include "depvrVolumeIO.h"
#include "itkMetaDataObject.h"
#include "gtest/gtest.h"
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

using namespace depvr;

namespace
{
std::string
TempDir()
{
  char pattern[] = "/tmp/depvrDicomXXXXXX";
  return ::mkdtemp(pattern);
}

const char * const kExplicitLittle = "1.2.840.10008.1.2.1";
const char * const kExplicitBig = "1.2.840.10008.1.2.2";
const char * const kImplicitLittle = "1.2.840.10008.1.2";

/** A DICOM Part 10 file as bytes: 128-byte preamble, "DICM", the file meta information
 * (explicit VR little endian, as the standard requires) and the data set in its transfer syntax.
 * Elements are given as text (DS, IS, CS, UI, ...), as US numbers, or as raw pixel bytes. */
class DicomWriter
{
public:
  explicit DicomWriter(const std::string & transferSyntax = kExplicitLittle)
    : m_Syntax(transferSyntax)
  {
    Text(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.4"); // MR Image Storage
    Text(0x0008, 0x0018, "UI", "1.2.826.0.1.3680043.2.1125.99.1");
    Text(0x0008, 0x0060, "CS", "MR");
    Text(0x0020, 0x000e, "UI", "1.2.826.0.1.3680043.2.1125.99.2");
    Text(0x0028, 0x0004, "CS", "MONOCHROME2");
    Us(0x0028, 0x0002, 1);
  }
  void
  Text(uint16_t group, uint16_t element, const std::string & vr, std::string value)
  {
    if (value.size() % 2)
      value += vr == "UI" ? '\0' : ' ';
    m_Elements[Key(group, element)] = { vr, value };
  }
  void
  Us(uint16_t group, uint16_t element, uint16_t value)
  {
    std::string bytes(2, '\0');
    bytes[Big() ? 1 : 0] = static_cast<char>(value & 0xff);
    bytes[Big() ? 0 : 1] = static_cast<char>(value >> 8);
    m_Elements[Key(group, element)] = { "US", bytes };
  }
  void
  Remove(uint16_t group, uint16_t element)
  {
    m_Elements.erase(Key(group, element));
  }
  /** Rows x Columns x frames of unsigned or signed integers of `bits` (8, 16, 32) in the transfer
   * syntax's byte order; value(i) gives stored value i (frames one after the other). */
  template <typename TValue>
  void
  Pixels(unsigned int rows, unsigned int columns, unsigned int frames, unsigned int bits, bool isSigned,
         TValue value)
  {
    Us(0x0028, 0x0010, static_cast<uint16_t>(rows));
    Us(0x0028, 0x0011, static_cast<uint16_t>(columns));
    Us(0x0028, 0x0100, static_cast<uint16_t>(bits));
    Us(0x0028, 0x0101, static_cast<uint16_t>(bits));
    Us(0x0028, 0x0102, static_cast<uint16_t>(bits - 1));
    Us(0x0028, 0x0103, isSigned ? 1 : 0);
    if (frames > 1)
      Text(0x0028, 0x0008, "IS", std::to_string(frames));
    std::string data;
    const std::size_t n = std::size_t{ rows } * columns * frames;
    for (std::size_t i = 0; i < n; ++i)
    {
      const uint64_t v = static_cast<uint64_t>(static_cast<int64_t>(value(i)));
      for (unsigned int b = 0; b < bits / 8; ++b)
        data += static_cast<char>((v >> (8 * (Big() ? bits / 8 - 1 - b : b))) & 0xff);
    }
    if (data.size() % 2)
      data += '\0';
    m_Elements[Key(0x7fe0, 0x0010)] = { bits > 8 ? "OW" : "OB", data };
  }
  /** 1-bit pixels, packed as DICOM (and pydicom) do: pixel i is bit i % 8 of byte i / 8. */
  template <typename TBit>
  void
  Bits(unsigned int rows, unsigned int columns, TBit bit)
  {
    Pixels(rows, columns, 1, 8, false, [](std::size_t) { return 0; });
    Us(0x0028, 0x0100, 1);
    Us(0x0028, 0x0101, 1);
    Us(0x0028, 0x0102, 0);
    std::string data((std::size_t{ rows } * columns + 7) / 8, '\0');
    for (std::size_t i = 0; i < std::size_t{ rows } * columns; ++i)
      data[i / 8] = static_cast<char>(data[i / 8] | (bit(i) ? 1 << (i % 8) : 0));
    if (data.size() % 2)
      data += '\0';
    m_Elements[Key(0x7fe0, 0x0010)] = { "OB", data };
  }
  /** Position, orientation (row, column directions) and pixel spacing (between rows, columns). */
  void
  Plane(const std::string & position, const std::string & orientation = "1\\0\\0\\0\\1\\0",
        const std::string & spacing = "0.5\\0.75")
  {
    Text(0x0020, 0x0032, "DS", position);
    Text(0x0020, 0x0037, "DS", orientation);
    Text(0x0028, 0x0030, "DS", spacing);
  }
  void
  Write(const std::string & path) const
  {
    std::string meta;
    AppendExplicitLittle(meta, 0x0002, 0x0001, "OB", std::string("\0\1", 2));
    AppendExplicitLittle(meta, 0x0002, 0x0002, "UI", Padded(m_Elements.at(Key(0x0008, 0x0016)).second));
    AppendExplicitLittle(meta, 0x0002, 0x0003, "UI", Padded(m_Elements.at(Key(0x0008, 0x0018)).second));
    AppendExplicitLittle(meta, 0x0002, 0x0010, "UI", Padded(m_Syntax));
    std::string length(4, '\0');
    for (int b = 0; b < 4; ++b)
      length[b] = static_cast<char>((meta.size() >> (8 * b)) & 0xff);
    std::string file(128, '\0');
    file += "DICM";
    AppendExplicitLittle(file, 0x0002, 0x0000, "UL", length);
    file += meta;
    for (const auto & e : m_Elements)
      Append(file, static_cast<uint16_t>(e.first >> 16), static_cast<uint16_t>(e.first & 0xffff),
             e.second.first, e.second.second);
    std::ofstream(path, std::ios::binary).write(file.data(), static_cast<std::streamsize>(file.size()));
  }

private:
  static uint32_t
  Key(uint16_t group, uint16_t element)
  {
    return (uint32_t{ group } << 16) | element;
  }
  bool
  Big() const
  {
    return m_Syntax == kExplicitBig;
  }
  static std::string
  Padded(std::string uid)
  {
    if (uid.size() % 2)
      uid += '\0';
    return uid;
  }
  static void
  Put16(std::string & out, uint16_t v, bool big)
  {
    out += static_cast<char>(big ? v >> 8 : v & 0xff);
    out += static_cast<char>(big ? v & 0xff : v >> 8);
  }
  static void
  Put32(std::string & out, uint32_t v, bool big)
  {
    for (int b = 0; b < 4; ++b)
      out += static_cast<char>((v >> (8 * (big ? 3 - b : b))) & 0xff);
  }
  static void
  AppendExplicitLittle(std::string & out, uint16_t group, uint16_t element, const std::string & vr,
                       const std::string & value)
  {
    AppendWith(out, group, element, vr, value, false, true);
  }
  void
  Append(std::string & out, uint16_t group, uint16_t element, const std::string & vr,
         const std::string & value) const
  {
    AppendWith(out, group, element, vr, value, Big(), m_Syntax != kImplicitLittle);
  }
  static void
  AppendWith(std::string & out, uint16_t group, uint16_t element, const std::string & vr,
             const std::string & value, bool big, bool explicitVR)
  {
    Put16(out, group, big);
    Put16(out, element, big);
    if (!explicitVR)
      Put32(out, static_cast<uint32_t>(value.size()), big);
    else if (vr == "OB" || vr == "OW" || vr == "SQ" || vr == "UN" || vr == "UT")
    {
      out += vr;
      out += std::string(2, '\0');
      Put32(out, static_cast<uint32_t>(value.size()), big);
    }
    else
    {
      out += vr;
      Put16(out, static_cast<uint16_t>(value.size()), big);
    }
    out += value;
  }

  std::string m_Syntax;
  std::map<uint32_t, std::pair<std::string, std::string>> m_Elements;
};

std::string
RefusalOf(const std::string & path, const ReadOptions & options = ReadOptions())
{
  try
  {
    ReadVolume(path, options);
  }
  catch (const UserError & e)
  {
    return e.what();
  }
  return "";
}

/** A series of `n` 4 x 3 slices, slice k at `position(k)`, value 100 k + i. */
template <typename TPosition>
void
WriteSeries(const std::string & dir, unsigned int n, TPosition position,
            const std::string & orientation = "1\\0\\0\\0\\1\\0")
{
  for (unsigned int k = 0; k < n; ++k)
  {
    DicomWriter w;
    w.Text(0x0008, 0x0018, "UI", "1.2.826.0.1.3680043.2.1125.99.1." + std::to_string(k + 1));
    w.Pixels(3, 4, 1, 16, false, [k](std::size_t i) { return 100 * k + i; });
    w.Plane(position(k), orientation);
    w.Write(dir + "/slice" + std::to_string(k) + ".dcm");
  }
}
} // namespace

TEST(DicomReader, BigEndian32BitDoseIsReadAsStoredTimesDoseGridScaling)
{
  // GDCM swaps big-endian OW data as 16-bit words: 32-bit values came out with their halves
  // exchanged (pydicom's rtdose_expb.dcm read 23068690..4292345856 instead of 795000..1254000).
  const std::string path = TempDir() + "/dose.dcm";
  DicomWriter w(kExplicitBig);
  w.Text(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.481.2");
  w.Text(0x0008, 0x0060, "CS", "RTDOSE");
  w.Text(0x3004, 0x000e, "DS", "1e-06");
  w.Pixels(2, 3, 1, 32, false, [](std::size_t i) { return 795000 + 91827 * i; });
  w.Write(path);
  const auto v = ReadVolume(path, ReadOptions());
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_EQ(v->GetBufferPointer()[i], static_cast<float>((795000.0 + 91827.0 * i) * 1e-6)) << i;
  EXPECT_EQ(ReadVolumeHeader(path).PixelType, "unsigned_int");
}

TEST(DicomReader, SignedValuesOfEveryWidthAndByteOrderAreRescaledAsPydicom)
{
  const std::string dir = TempDir();
  for (const char * syntax : { kExplicitLittle, kExplicitBig, kImplicitLittle })
  {
    for (unsigned int bits : { 8u, 16u, 32u })
    {
      const std::string path = dir + "/s" + std::to_string(bits) + syntax + ".dcm";
      DicomWriter w(syntax);
      w.Text(0x0028, 0x1053, "DS", "0.25");
      w.Text(0x0028, 0x1052, "DS", "-7.5");
      w.Pixels(2, 2, 1, bits, true,
               [](std::size_t i) { return i % 2 ? -100 - static_cast<int>(i) : 90 + static_cast<int>(i); });
      w.Write(path);
      const auto v = ReadVolume(path, ReadOptions());
      for (int i = 0; i < 4; ++i)
      {
        const double stored = i % 2 ? -100 - i : 90 + i;
        EXPECT_EQ(v->GetBufferPointer()[i], static_cast<float>(stored * 0.25 + -7.5))
          << syntax << " " << bits << " " << i;
      }
    }
  }
}

TEST(DicomReader, RescaleNeedsBothSlopeAndInterceptAsInPydicom)
{
  const std::string path = TempDir() + "/slope.dcm";
  DicomWriter w;
  w.Text(0x0028, 0x1053, "DS", "2");
  w.Pixels(1, 2, 1, 16, false, [](std::size_t i) { return 10 + i; });
  w.Write(path);
  const auto v = ReadVolume(path, ReadOptions());
  EXPECT_EQ(v->GetBufferPointer()[0], 10.0f);
  EXPECT_EQ(v->GetBufferPointer()[1], 11.0f);
}

TEST(DicomReader, OneBitSegmentationReadsAsZeroAndOne)
{
  const std::string path = TempDir() + "/seg.dcm";
  DicomWriter w;
  const auto bit = [](std::size_t i) { return (i * 7 + i / 3) % 5 < 2; };
  w.Bits(5, 3, bit); // 15 bits: not a whole number of bytes
  w.Write(path);
  const auto v = ReadVolume(path, ReadOptions());
  for (std::size_t i = 0; i < 15; ++i)
    EXPECT_EQ(v->GetBufferPointer()[i], bit(i) ? 1.0f : 0.0f) << i;
  EXPECT_EQ(ReadVolumeHeader(path).PixelType, "bit");
}

TEST(DicomReader, Monochrome1KeepsItsValuesAndSaysSo)
{
  // ITK's GDCMImageIO inverted MONOCHROME1 before rescaling: 0.684 (4095 - s) + 200.
  const std::string path = TempDir() + "/cr.dcm";
  DicomWriter w;
  w.Text(0x0028, 0x0004, "CS", "MONOCHROME1");
  w.Text(0x0028, 0x1053, "DS", "0.684");
  w.Text(0x0028, 0x1052, "DS", "200");
  w.Text(0x0018, 0x1164, "DS", "0.1\\0.125"); // ImagerPixelSpacing only
  w.Pixels(2, 2, 1, 16, false, [](std::size_t i) { return 1000 * i; });
  w.Write(path);
  const auto v = ReadVolume(path, ReadOptions());
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(v->GetBufferPointer()[i], static_cast<float>(1000.0 * i * 0.684 + 200.0)) << i;
  const VolumeHeader h = ReadVolumeHeader(path);
  EXPECT_EQ(h.Photometric, "MONOCHROME1");
  std::string photometric; // where the render sidecar finds it (ITK GDCMImageIO's key)
  EXPECT_TRUE(itk::ExposeMetaData<std::string>(v->GetMetaDataDictionary(), "0028|0004", photometric));
  EXPECT_EQ(photometric, "MONOCHROME1");
  EXPECT_EQ(h.SpacingSource, "ImagerPixelSpacing");
  EXPECT_DOUBLE_EQ(v->GetSpacing()[0], 0.125); // between columns
  EXPECT_DOUBLE_EQ(v->GetSpacing()[1], 0.1);   // between rows
}

TEST(DicomReader, PixelSpacingHoldsWithoutPositionOrOrientation)
{
  // Secondary captures (pydicom's JPEG-lossy.dcm) have PixelSpacing 2.26 but no plane: 1 mm before.
  const std::string path = TempDir() + "/sc.dcm";
  DicomWriter w;
  w.Text(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.7");
  w.Text(0x0028, 0x0030, "DS", "2.26\\2.26");
  w.Pixels(2, 2, 1, 8, false, [](std::size_t i) { return i; });
  w.Write(path);
  const auto v = ReadVolume(path, ReadOptions());
  EXPECT_DOUBLE_EQ(v->GetSpacing()[0], 2.26);
  EXPECT_DOUBLE_EQ(v->GetSpacing()[1], 2.26);
  EXPECT_EQ(ReadVolumeHeader(path).SpacingSource, "PixelSpacing");
}

TEST(DicomReader, FileEndingInsideItsPixelDataIsRefused)
{
  const std::string dir = TempDir();
  DicomWriter w;
  w.Pixels(16, 16, 1, 16, false, [](std::size_t i) { return i; });
  w.Write(dir + "/whole.dcm");
  std::ifstream in(dir + "/whole.dcm", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/cut.dcm", std::ios::binary)
    .write(bytes.data(), static_cast<std::streamsize>(bytes.size() - 62));
  const std::string why = RefusalOf(dir + "/cut.dcm");
  EXPECT_NE(why.find("ends inside its pixel data"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;
}

TEST(DicomReader, FramesArePlacedByGridFrameOffsetVectorAndMayDescend)
{
  const std::string path = TempDir() + "/dose.dcm";
  DicomWriter w;
  w.Text(0x0008, 0x0060, "CS", "RTDOSE");
  w.Plane("10\\20\\30", "0\\1\\0\\0\\0\\-1", "2\\3"); // sagittal: row along +y, column along -z
  w.Text(0x3004, 0x000c, "DS", "0\\-2.5\\-5\\-7.5");
  w.Pixels(2, 2, 4, 16, false, [](std::size_t i) { return i; });
  w.Write(path);
  const auto v = ReadVolume(path, ReadOptions());
  EXPECT_EQ(v->GetLargestPossibleRegion().GetSize()[2], 4u);
  EXPECT_DOUBLE_EQ(v->GetSpacing()[2], 2.5);
  // normal = row x column = (0,1,0) x (0,0,-1) = (-1,0,0); the frames go the other way.
  EXPECT_DOUBLE_EQ(v->GetDirection()(0, 2), 1.0);
  EXPECT_DOUBLE_EQ(v->GetOrigin()[0], 10.0);
  EXPECT_DOUBLE_EQ(v->GetSpacing()[0], 3.0);
  EXPECT_DOUBLE_EQ(v->GetSpacing()[1], 2.0);
}

TEST(DicomReader, FramesUnevenlyPlacedAreRefused)
{
  const std::string path = TempDir() + "/dose.dcm";
  DicomWriter w;
  w.Plane("0\\0\\0");
  w.Text(0x3004, 0x000c, "DS", "0\\2\\5");
  w.Pixels(2, 2, 3, 16, false, [](std::size_t i) { return i; });
  w.Write(path);
  EXPECT_NE(RefusalOf(path).find("frames are not evenly spaced"), std::string::npos) << RefusalOf(path);
}

TEST(DicomReader, OrientationWhoseDirectionsAreNotPerpendicularIsRefused)
{
  const std::string path = TempDir() + "/sheared.dcm";
  DicomWriter w;
  w.Plane("0\\0\\0", "1\\0\\0\\0.1\\1\\0");
  w.Pixels(2, 2, 1, 16, false, [](std::size_t i) { return i; });
  w.Write(path);
  EXPECT_NE(RefusalOf(path).find("not perpendicular"), std::string::npos) << RefusalOf(path);
}

TEST(DicomReader, NumberOfFramesThatIsNotANumberIsRefused)
{
  const std::string path = TempDir() + "/bad.dcm";
  DicomWriter w;
  w.Pixels(2, 2, 1, 16, false, [](std::size_t i) { return i; });
  w.Text(0x0028, 0x0008, "IS", "1A");
  w.Write(path);
  EXPECT_NE(RefusalOf(path).find("NumberOfFrames (0028,0008) '1A'"), std::string::npos) << RefusalOf(path);
}

TEST(DicomReader, PaletteColourIsRefused)
{
  const std::string path = TempDir() + "/palette.dcm";
  DicomWriter w;
  w.Text(0x0028, 0x0004, "CS", "PALETTE COLOR");
  w.Pixels(2, 2, 1, 8, false, [](std::size_t i) { return i; });
  w.Write(path);
  EXPECT_NE(RefusalOf(path).find("PALETTE COLOR"), std::string::npos) << RefusalOf(path);
}

TEST(DicomReader, SeriesIsSortedAlongItsNormal)
{
  // An oblique series written in shuffled order: slice k at 2.5 k mm along the normal.
  const std::string dir = TempDir();
  const double c = std::cos(0.3), s = std::sin(0.3);
  std::ostringstream orientation;
  orientation.precision(12);
  orientation << c << "\\" << s << "\\0\\0\\0\\-1"; // row (c, s, 0), column (0, 0, -1): normal (-s, c, 0)
  const unsigned int order[5] = { 3, 0, 4, 1, 2 };
  WriteSeries(
    dir, 5,
    [&](unsigned int k) {
      std::ostringstream p;
      p.precision(12);
      const double d = 2.5 * order[k];
      p << 5 - s * d << "\\" << -7 + c * d << "\\" << 11;
      return p.str();
    },
    orientation.str());
  const auto v = ReadVolume(dir, ReadOptions());
  ASSERT_EQ(v->GetLargestPossibleRegion().GetSize()[2], 5u);
  EXPECT_NEAR(v->GetSpacing()[2], 2.5, 1e-9);
  EXPECT_NEAR(v->GetOrigin()[0], 5.0, 1e-9);
  EXPECT_NEAR(v->GetOrigin()[1], -7.0, 1e-9);
  EXPECT_NEAR(v->GetDirection()(0, 2), -s, 1e-9);
  EXPECT_NEAR(v->GetDirection()(1, 2), c, 1e-9);
  for (unsigned int z = 0; z < 5; ++z)
  {
    // Slice z of the volume is the file written with order[k] == z.
    unsigned int k = 0;
    while (order[k] != z)
      ++k;
    EXPECT_EQ(v->GetPixel({ { 1, 2, z } }), static_cast<float>(100 * k + 2 * 4 + 1)) << z;
  }
}

TEST(DicomReader, SeriesOfTwoOrientationsIsRefused)
{
  const std::string dir = TempDir();
  WriteSeries(dir, 3, [](unsigned int k) { return "0\\0\\" + std::to_string(2 * k); });
  DicomWriter w;
  w.Text(0x0008, 0x0018, "UI", "1.2.826.0.1.3680043.2.1125.99.1.9");
  w.Pixels(3, 4, 1, 16, false, [](std::size_t i) { return i; });
  w.Plane("0\\0\\6", "1\\0\\0\\0\\0\\-1");
  w.Write(dir + "/coronal.dcm");
  EXPECT_NE(RefusalOf(dir).find("slices of different orientations"), std::string::npos) << RefusalOf(dir);
}

TEST(DicomReader, SeriesWithTwoSlicesAtOnePositionIsRefused)
{
  const std::string dir = TempDir();
  WriteSeries(dir, 4, [](unsigned int k) { return "0\\0\\" + std::to_string(k < 2 ? 0 : k); });
  EXPECT_NE(RefusalOf(dir).find("are at the same position"), std::string::npos) << RefusalOf(dir);
}

TEST(DicomReader, SeriesWithAMissingSliceIsRefused)
{
  const std::string dir = TempDir();
  WriteSeries(dir, 4, [](unsigned int k) { return "0\\0\\" + std::to_string(k < 2 ? 2 * k : 2 * k + 2); });
  EXPECT_NE(RefusalOf(dir).find("slices are not evenly spaced"), std::string::npos) << RefusalOf(dir);
}

TEST(DicomReader, SeriesShiftedWithinItsPlaneIsRefused)
{
  // A tilted gantry: each slice moves 1 mm along y as it moves 2 mm along its normal z.
  const std::string dir = TempDir();
  WriteSeries(dir, 4,
              [](unsigned int k) { return "0\\" + std::to_string(k) + "\\" + std::to_string(2 * k); });
  EXPECT_NE(RefusalOf(dir).find("not stacked along their normal"), std::string::npos) << RefusalOf(dir);
}

TEST(DicomReader, DirectorySkipsAFileTheLibraryCannotParseWithAWarning)
{
  const std::string dir = TempDir();
  WriteSeries(dir, 3, [](unsigned int k) { return "0\\0\\" + std::to_string(3 * k); });
  std::string junk(128, '\0');
  junk += "DICM";
  junk += std::string("\x02\x00\x10\x00UI\xff\xff", 8) + std::string(40, 'x');
  std::ofstream(dir + "/junk.dcm", std::ios::binary)
    .write(junk.data(), static_cast<std::streamsize>(junk.size()));
  std::ofstream(dir + "/README").write("not DICOM\n", 10);
  ::testing::internal::CaptureStderr();
  const auto v = ReadVolume(dir, ReadOptions());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(v->GetLargestPossibleRegion().GetSize()[2], 3u);
  EXPECT_NE(err.find("depvr: warning: " + dir + "/junk.dcm: skipped: "), std::string::npos) << err;
  EXPECT_EQ(err.find("README"), std::string::npos) << err; // not DICOM: not a word
}

TEST(DicomReader, ChildThatAbortsIsDescribedAndTheCallerGoesOn)
{
  io_detail::ChildProcess child([](io_detail::ChildProcess::Writer & out) {
    out.Send('F', "first");
    std::abort();
  });
  char kind = 0;
  uint64_t length = 0;
  std::string text;
  ASSERT_TRUE(child.ReadHeader(kind, length));
  ASSERT_TRUE(child.ReadPayload(text, length));
  EXPECT_EQ(kind, 'F');
  EXPECT_EQ(text, "first");
  EXPECT_FALSE(child.ReadHeader(kind, length));
  EXPECT_NE(child.Wait().find("killed by signal " + std::to_string(SIGABRT)), std::string::npos);
}

TEST(DicomReader, ChildThatHangsIsStoppedAfterTheIdleTimeAndDescribed)
{
  pid_t pid = 0;
  {
    io_detail::ChildProcess child(
      [](io_detail::ChildProcess::Writer & out) {
        out.Send('P', std::to_string(::getpid()));
        for (;;)
          ::pause(); // a library looping on a crafted file, without a message
      },
      0, 0.5);
    char kind = 0;
    uint64_t length = 0;
    std::string text;
    ASSERT_TRUE(child.ReadHeader(kind, length) && child.ReadPayload(text, length));
    pid = std::stoi(text);
    EXPECT_FALSE(child.ReadHeader(kind, length));
    EXPECT_EQ(child.Wait(), "sent nothing for 0.5 s and was stopped");
  }
  EXPECT_NE(::kill(pid, 0), 0); // reaped: no such process
}

TEST(DicomReader, ChildThatThrowsSendsTheExceptionAndAChildStillWritingIsEndedByItsOwner)
{
  {
    io_detail::ChildProcess child(
      [](io_detail::ChildProcess::Writer &) { throw std::runtime_error("no such thing"); });
    char kind = 0;
    uint64_t length = 0;
    std::string text;
    ASSERT_TRUE(child.ReadHeader(kind, length) && child.ReadPayload(text, length));
    EXPECT_EQ(kind, 'X');
    EXPECT_EQ(text, "no such thing");
    EXPECT_EQ(child.Wait(), "");
  }
  // Destroyed while the child would write forever: killed and reaped, no process left.
  pid_t pid = 0;
  {
    io_detail::ChildProcess child([](io_detail::ChildProcess::Writer & out) {
      out.Send('P', std::to_string(::getpid()));
      for (;;)
        out.Send('F', std::string(1 << 16, 'x'));
    });
    char kind = 0;
    uint64_t length = 0;
    std::string text;
    ASSERT_TRUE(child.ReadHeader(kind, length) && child.ReadPayload(text, length));
    pid = std::stoi(text);
  }
  EXPECT_NE(::kill(pid, 0), 0); // reaped: no such process
}
