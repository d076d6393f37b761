// One DICOM file read with GDCM, in a child process only (depvrDicomInternal.h): its header as a
// DicomFileInfo, and its pixels as float with the values pydicom gives.
#include "depvrDicomInternal.h"

#include "gdcmDataSet.h"
#include "gdcmFileMetaInformation.h"
#include "gdcmPixmap.h"
#include "gdcmPixmapReader.h"
#include "gdcmReader.h"
#include "gdcmSequenceOfItems.h"
#include "gdcmTrace.h"
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace depvr
{
namespace io_detail
{
namespace
{
const gdcm::Tag kPixelData(0x7fe0, 0x0010);

/** The value of an element as text, without the padding DICOM adds (trailing spaces and NULs,
 * leading spaces). False when the element is absent or empty. */
bool
Text(const gdcm::DataSet & ds, const gdcm::Tag & tag, std::string & out)
{
  if (!ds.FindDataElement(tag))
    return false;
  const gdcm::ByteValue * bv = ds.GetDataElement(tag).GetByteValue();
  if (!bv || bv->GetLength() == 0)
    return false;
  out.assign(bv->GetPointer(), bv->GetLength());
  while (!out.empty() && (out.back() == ' ' || out.back() == '\0'))
    out.pop_back();
  out.erase(0, out.find_first_not_of(' '));
  return !out.empty();
}

/** A US attribute (GDCM has already put it in the machine's byte order). */
bool
Unsigned16(const gdcm::DataSet & ds, const gdcm::Tag & tag, unsigned int & out)
{
  if (!ds.FindDataElement(tag))
    return false;
  const gdcm::ByteValue * bv = ds.GetDataElement(tag).GetByteValue();
  if (!bv || bv->GetLength() < 2)
    return false;
  uint16_t v;
  std::memcpy(&v, bv->GetPointer(), 2);
  out = v;
  return true;
}

std::string
TagName(const gdcm::Tag & tag)
{
  char s[16];
  std::snprintf(s, sizeof(s), "(%04X,%04X)", tag.GetGroup(), tag.GetElement());
  return s;
}

/** A decimal string (DS) attribute: numbers separated by backslashes. Throws
 * std::invalid_argument, naming the attribute, when a value is not a number. */
bool
Decimals(const gdcm::DataSet & ds, const gdcm::Tag & tag, const char * name, std::vector<double> & out)
{
  std::string text;
  if (!Text(ds, tag, text))
    return false;
  out.clear();
  std::size_t start = 0;
  while (start <= text.size())
  {
    std::size_t end = text.find('\\', start);
    if (end == std::string::npos)
      end = text.size();
    std::string item = text.substr(start, end - start);
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    double v = 0.0;
    const char * first = item.data() + (!item.empty() && item[0] == '+'); // DS allows a leading '+'
    const auto r = std::from_chars(first, item.data() + item.size(), v);
    if (item.empty() || r.ec != std::errc() || r.ptr != item.data() + item.size())
    {
      throw std::invalid_argument(std::string(name) + " " + TagName(tag) + " '" + text +
                                  "' is not a list of numbers");
    }
    out.push_back(v);
    start = end + 1;
  }
  return true;
}

bool
Decimal(const gdcm::DataSet & ds, const gdcm::Tag & tag, const char * name, double & out)
{
  std::vector<double> v;
  if (!Decimals(ds, tag, name, v))
    return false;
  out = v.front();
  return true;
}

/** The first item's data set of a sequence in ds, or null. */
const gdcm::DataSet *
FirstItem(const gdcm::DataSet & ds, const gdcm::Tag & tag, gdcm::SmartPointer<gdcm::SequenceOfItems> & keep)
{
  if (!ds.FindDataElement(tag))
    return nullptr;
  keep = ds.GetDataElement(tag).GetValueAsSQ();
  if (!keep || keep->GetNumberOfItems() == 0)
    return nullptr;
  return &keep->GetItem(1).GetNestedDataSet();
}

/** An enhanced image's attribute for one frame: in the frame's functional group (sequence
 * `macro` of the frame's item), else in the shared functional groups (pydicom's order). */
bool
FrameDecimals(const gdcm::DataSet * frame, const gdcm::DataSet * shared, const gdcm::Tag & macro,
              const gdcm::Tag & tag, const char * name, std::vector<double> & out)
{
  for (const gdcm::DataSet * group : { frame, shared })
  {
    gdcm::SmartPointer<gdcm::SequenceOfItems> keep;
    const gdcm::DataSet * item = group ? FirstItem(*group, macro, keep) : nullptr;
    if (item && Decimals(*item, tag, name, out))
      return true;
  }
  return false;
}

void
ParseHeader(const gdcm::File & file, DicomFileInfo & f)
{
  const gdcm::FileMetaInformation & meta = file.GetHeader();
  Text(meta, gdcm::Tag(0x0002, 0x0010), f.TransferSyntax);
  const gdcm::DataSet & ds = file.GetDataSet();
  Text(ds, gdcm::Tag(0x0008, 0x0016), f.SOPClassUID);
  Text(ds, gdcm::Tag(0x0008, 0x0060), f.Modality);
  Text(ds, gdcm::Tag(0x0020, 0x000e), f.SeriesUID);
  Text(ds, gdcm::Tag(0x0028, 0x0004), f.Photometric);
  std::string imageType;
  if (Text(ds, gdcm::Tag(0x0008, 0x0008), imageType))
    f.Mosaic = ("\\" + imageType + "\\").find("\\MOSAIC\\") != std::string::npos;
  f.Image =
    Unsigned16(ds, gdcm::Tag(0x0028, 0x0010), f.Rows) && Unsigned16(ds, gdcm::Tag(0x0028, 0x0011), f.Columns);
  Unsigned16(ds, gdcm::Tag(0x0028, 0x0002), f.Samples);
  Unsigned16(ds, gdcm::Tag(0x0028, 0x0100), f.BitsAllocated);
  Unsigned16(ds, gdcm::Tag(0x0028, 0x0101), f.BitsStored);
  Unsigned16(ds, gdcm::Tag(0x0028, 0x0103), f.PixelRepresentation);
  std::string frames;
  if (Text(ds, gdcm::Tag(0x0028, 0x0008), frames))
  {
    uint64_t n = 0;
    const char * first = frames.data() + (frames[0] == '+');
    const auto r = std::from_chars(first, frames.data() + frames.size(), n);
    if (r.ec != std::errc() || r.ptr != frames.data() + frames.size() || n == 0)
      throw std::invalid_argument("NumberOfFrames (0028,0008) '" + frames + "' is not a positive integer");
    f.Frames = n;
  }
  Decimals(ds, gdcm::Tag(0x0020, 0x0032), "ImagePositionPatient", f.Position);
  Decimals(ds, gdcm::Tag(0x0020, 0x0037), "ImageOrientationPatient", f.Orientation);
  if (Decimals(ds, gdcm::Tag(0x0028, 0x0030), "PixelSpacing", f.PixelSpacing))
    f.SpacingSource = "PixelSpacing";
  else if (Decimals(ds, gdcm::Tag(0x0018, 0x1164), "ImagerPixelSpacing", f.PixelSpacing))
    f.SpacingSource = "ImagerPixelSpacing";
  if (!Decimal(ds, gdcm::Tag(0x0018, 0x0088), "SpacingBetweenSlices", f.SliceSpacing))
    Decimal(ds, gdcm::Tag(0x0018, 0x0050), "SliceThickness", f.SliceSpacing);
  Decimals(ds, gdcm::Tag(0x3004, 0x000c), "GridFrameOffsetVector", f.FrameOffsets);
  f.HasDoseGridScaling = Decimal(ds, gdcm::Tag(0x3004, 0x000e), "DoseGridScaling", f.DoseGridScaling);
  f.ModalityLUT = ds.FindDataElement(gdcm::Tag(0x0028, 0x3000));
  double slope = 1.0, intercept = 0.0;
  // pydicom applies the rescale only when both attributes are there (apply_modality_lut).
  if (Decimal(ds, gdcm::Tag(0x0028, 0x1053), "RescaleSlope", slope) &&
      Decimal(ds, gdcm::Tag(0x0028, 0x1052), "RescaleIntercept", intercept))
  {
    f.Slopes = { slope };
    f.Intercepts = { intercept };
  }

  // Enhanced multi-frame images keep geometry and rescale in their functional groups.
  const gdcm::Tag perFrameTag(0x5200, 0x9230), sharedTag(0x5200, 0x9229);
  gdcm::SmartPointer<gdcm::SequenceOfItems> perFrame, sharedSeq;
  const gdcm::DataSet * shared = FirstItem(ds, sharedTag, sharedSeq);
  if (ds.FindDataElement(perFrameTag))
    perFrame = ds.GetDataElement(perFrameTag).GetValueAsSQ();
  if (!perFrame || perFrame->GetNumberOfItems() == 0)
    return;
  if (perFrame->GetNumberOfItems() < f.Frames) // more items than frames: the first ones, as pydicom
  {
    throw std::invalid_argument("PerFrameFunctionalGroupsSequence has " +
                                std::to_string(perFrame->GetNumberOfItems()) + " items for " +
                                std::to_string(f.Frames) + " frames");
  }
  const bool topRescale = !f.Slopes.empty();
  std::vector<double> slopes, intercepts;
  for (uint64_t k = 0; k < f.Frames; ++k)
  {
    const gdcm::DataSet * frame = &perFrame->GetItem(k + 1).GetNestedDataSet();
    std::vector<double> v;
    if (FrameDecimals(frame, shared, gdcm::Tag(0x0020, 0x9113), gdcm::Tag(0x0020, 0x0032),
                      "ImagePositionPatient", v) &&
        v.size() == 3)
      f.FramePositions.insert(f.FramePositions.end(), v.begin(), v.end());
    if (FrameDecimals(frame, shared, gdcm::Tag(0x0020, 0x9116), gdcm::Tag(0x0020, 0x0037),
                      "ImageOrientationPatient", v) &&
        v.size() == 6)
      f.FrameOrientations.insert(f.FrameOrientations.end(), v.begin(), v.end());
    if (FrameDecimals(frame, shared, gdcm::Tag(0x0028, 0x9110), gdcm::Tag(0x0028, 0x0030), "PixelSpacing",
                      v) &&
        v.size() == 2)
      f.FrameSpacings.insert(f.FrameSpacings.end(), v.begin(), v.end());
    if (k == 0 && f.SliceSpacing == 0.0 &&
        (FrameDecimals(frame, shared, gdcm::Tag(0x0028, 0x9110), gdcm::Tag(0x0018, 0x0088),
                       "SpacingBetweenSlices", v) ||
         FrameDecimals(frame, shared, gdcm::Tag(0x0028, 0x9110), gdcm::Tag(0x0018, 0x0050), "SliceThickness",
                       v)))
      f.SliceSpacing = v.front();
    std::vector<double> s, i;
    if (!topRescale &&
        FrameDecimals(frame, shared, gdcm::Tag(0x0028, 0x9145), gdcm::Tag(0x0028, 0x1053), "RescaleSlope",
                      s) &&
        FrameDecimals(frame, shared, gdcm::Tag(0x0028, 0x9145), gdcm::Tag(0x0028, 0x1052), "RescaleIntercept",
                      i))
    {
      slopes.push_back(s.front());
      intercepts.push_back(i.front());
    }
  }
  if (!topRescale && slopes.size() == f.Frames)
  {
    f.Slopes = slopes;
    f.Intercepts = intercepts;
  }
  // Only complete per-frame geometry counts: a frame without it leaves the frames unplaced.
  if (f.FramePositions.size() != 3 * f.Frames)
    f.FramePositions.clear();
  if (f.FrameOrientations.size() != 6 * f.Frames)
    f.FrameOrientations.clear();
  if (f.FrameSpacings.size() != 2 * f.Frames)
    f.FrameSpacings.clear();
}

void
QuietGDCM()
{
  gdcm::Trace::SetWarning(false);
  gdcm::Trace::SetError(false);
  gdcm::Trace::SetDebug(false);
}

/** How pydicom turns stored values into values: times the slope plus the intercept (only when
 * the file has both), times the RT dose grid scaling, all in float64; then to float. */
struct ValueMapping
{
  bool Rescale{ false };
  double Slope{ 1.0 }, Intercept{ 0.0 };
  bool Dose{ false };
  double DoseGridScaling{ 1.0 };

  float
  operator()(double v) const
  {
    if (Rescale)
    {
      v = v * Slope;
      v += Intercept;
    }
    if (Dose)
      v = v * DoseGridScaling;
    return static_cast<float>(v);
  }
};

uint8_t
Swapped(uint8_t v)
{
  return v;
}
uint16_t
Swapped(uint16_t v)
{
  return __builtin_bswap16(v);
}
uint32_t
Swapped(uint32_t v)
{
  return __builtin_bswap32(v);
}

template <typename TStored, bool TSwap>
TStored
Stored(const unsigned char * bytes, uint64_t i)
{
  using Unsigned = std::make_unsigned_t<TStored>;
  Unsigned u;
  std::memcpy(&u, bytes + i * sizeof(Unsigned), sizeof(Unsigned));
  return static_cast<TStored>(TSwap ? Swapped(u) : u);
}

/** Stored values [begin, end) of a pixel array of TStored, in the machine's byte order or
 * swapped. The two common mappings have loops of their own, which the compiler vectorises; they
 * compute what ValueMapping does, operation for operation. */
template <typename TStored, bool TSwap>
void
MapValues(const unsigned char * bytes, uint64_t begin, uint64_t end, const ValueMapping & map, float * out)
{
  if (!map.Rescale && !map.Dose)
  {
    for (uint64_t i = begin; i < end; ++i)
      out[i] = static_cast<float>(static_cast<double>(Stored<TStored, TSwap>(bytes, i)));
  }
  else if (!map.Dose)
  {
    const double slope = map.Slope, intercept = map.Intercept;
    for (uint64_t i = begin; i < end; ++i)
      out[i] = static_cast<float>(static_cast<double>(Stored<TStored, TSwap>(bytes, i)) * slope + intercept);
  }
  else
  {
    for (uint64_t i = begin; i < end; ++i)
      out[i] = map(static_cast<double>(Stored<TStored, TSwap>(bytes, i)));
  }
}

template <typename TStored>
void
MapValues(const unsigned char * bytes, uint64_t begin, uint64_t end, bool swap, const ValueMapping & map,
          float * out)
{
  swap ? MapValues<TStored, true>(bytes, begin, end, map, out)
       : MapValues<TStored, false>(bytes, begin, end, map, out);
}
} // namespace

void
to_json(nlohmann::json & j, const DicomFileInfo & f)
{
  j = nlohmann::json{ { "path", f.Path },
                      { "problem", f.Problem },
                      { "image", f.Image },
                      { "ts", f.TransferSyntax },
                      { "sop", f.SOPClassUID },
                      { "modality", f.Modality },
                      { "series", f.SeriesUID },
                      { "photometric", f.Photometric },
                      { "rows", f.Rows },
                      { "columns", f.Columns },
                      { "samples", f.Samples },
                      { "bits", f.BitsAllocated },
                      { "stored", f.BitsStored },
                      { "signed", f.PixelRepresentation },
                      { "frames", f.Frames },
                      { "position", f.Position },
                      { "orientation", f.Orientation },
                      { "spacing", f.PixelSpacing },
                      { "spacing_source", f.SpacingSource },
                      { "slice_spacing", f.SliceSpacing },
                      { "offsets", f.FrameOffsets },
                      { "frame_positions", f.FramePositions },
                      { "frame_orientations", f.FrameOrientations },
                      { "frame_spacings", f.FrameSpacings },
                      { "slopes", f.Slopes },
                      { "intercepts", f.Intercepts },
                      { "has_dose", f.HasDoseGridScaling },
                      { "dose", f.DoseGridScaling },
                      { "mosaic", f.Mosaic },
                      { "modality_lut", f.ModalityLUT } };
}

void
from_json(const nlohmann::json & j, DicomFileInfo & f)
{
  j.at("path").get_to(f.Path);
  j.at("problem").get_to(f.Problem);
  j.at("image").get_to(f.Image);
  j.at("ts").get_to(f.TransferSyntax);
  j.at("sop").get_to(f.SOPClassUID);
  j.at("modality").get_to(f.Modality);
  j.at("series").get_to(f.SeriesUID);
  j.at("photometric").get_to(f.Photometric);
  j.at("rows").get_to(f.Rows);
  j.at("columns").get_to(f.Columns);
  j.at("samples").get_to(f.Samples);
  j.at("bits").get_to(f.BitsAllocated);
  j.at("stored").get_to(f.BitsStored);
  j.at("signed").get_to(f.PixelRepresentation);
  j.at("frames").get_to(f.Frames);
  j.at("position").get_to(f.Position);
  j.at("orientation").get_to(f.Orientation);
  j.at("spacing").get_to(f.PixelSpacing);
  j.at("spacing_source").get_to(f.SpacingSource);
  j.at("slice_spacing").get_to(f.SliceSpacing);
  j.at("offsets").get_to(f.FrameOffsets);
  j.at("frame_positions").get_to(f.FramePositions);
  j.at("frame_orientations").get_to(f.FrameOrientations);
  j.at("frame_spacings").get_to(f.FrameSpacings);
  j.at("slopes").get_to(f.Slopes);
  j.at("intercepts").get_to(f.Intercepts);
  j.at("has_dose").get_to(f.HasDoseGridScaling);
  j.at("dose").get_to(f.DoseGridScaling);
  j.at("mosaic").get_to(f.Mosaic);
  j.at("modality_lut").get_to(f.ModalityLUT);
}

bool
IsNativeTransferSyntax(const std::string & uid)
{
  return uid == "1.2.840.10008.1.2" || uid == "1.2.840.10008.1.2.1" || uid == "1.2.840.10008.1.2.2" ||
         uid == "1.2.840.10008.1.2.1.99";
}

bool
IsDicomFile(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  char head[132];
  return in.read(head, sizeof(head)) && std::memcmp(head + 128, "DICM", 4) == 0;
}

DicomFileInfo
ParseDicomFile(const std::string & path)
{
  QuietGDCM();
  DicomFileInfo f;
  f.Path = path;
  gdcm::Reader reader;
  reader.SetFileName(path.c_str());
  try
  {
    if (!reader.ReadUpToTag(kPixelData))
    {
      f.Problem = "GDCM cannot parse it as DICOM";
      return f;
    }
  }
  catch (const std::bad_alloc &) // the child's memory is capped (ScanFiles)
  {
    f.Problem =
      "GDCM cannot parse it: an element claims more bytes than a header can hold (a corrupt length, or a "
      "data set encoded otherwise than its transfer syntax says)";
    return f;
  }
  catch (const std::exception & e)
  {
    f.Problem = std::string("GDCM cannot parse it as DICOM (") + e.what() + ")";
    return f;
  }
  try
  {
    ParseHeader(reader.GetFile(), f);
  }
  catch (const std::exception & e)
  {
    f.Problem = e.what();
  }
  return f;
}

void
DecodeDicomFile(const DicomFileInfo & f, float * out)
{
  QuietGDCM();
  const uint64_t pixels = uint64_t{ f.Rows } * f.Columns * f.Frames;
  if (f.Samples != 1 ||
      (f.BitsAllocated != 1 && f.BitsAllocated != 8 && f.BitsAllocated != 16 && f.BitsAllocated != 32))
  {
    throw std::runtime_error("pixel format not decoded (" + std::to_string(f.Samples) + " samples of " +
                             std::to_string(f.BitsAllocated) + " bits)");
  }
  const bool native = IsNativeTransferSyntax(f.TransferSyntax);
  // Native pixel data as stored (gdcm::Reader); encapsulated (RLE, JPEG, ...) through GDCM's codecs.
  gdcm::PixmapReader reader;
  reader.SetFileName(f.Path.c_str());
  // GDCM reads a file that ends inside its pixel data with the rest as zeros, and only warns.
  std::ostringstream warnings;
  gdcm::Trace::SetWarningStream(warnings);
  gdcm::Trace::SetWarning(true);
  const bool read = native ? reader.gdcm::Reader::Read() : reader.Read();
  gdcm::Trace::SetWarning(false);
  if (warnings.str().find("Incomplete Pixel Data") != std::string::npos)
  {
    throw std::runtime_error("the file ends inside its pixel data (a truncated file?)");
  }
  if (!read)
  {
    throw std::runtime_error("GDCM cannot read its pixel data");
  }
  const gdcm::DataSet & ds = reader.GetFile().GetDataSet();
  if (!ds.FindDataElement(kPixelData))
  {
    throw std::runtime_error("has no Pixel Data (7FE0,0010)");
  }
  std::vector<char> decoded;
  const unsigned char * bytes = nullptr;
  unsigned int bits = f.BitsAllocated;
  bool isSigned = f.PixelRepresentation == 1;
  bool bigEndian = false;
  if (native)
  {
    const gdcm::DataElement & de = ds.GetDataElement(kPixelData);
    const gdcm::ByteValue * bv = de.GetByteValue();
    if (!bv)
      throw std::runtime_error("its Pixel Data is encapsulated although the transfer syntax is native");
    const uint64_t expected = bits == 1 ? (pixels + 7) / 8 : pixels * (bits / 8);
    // pydicom's rule: the data may lack only the padding byte of an odd length.
    if (bv->GetLength() < expected)
    {
      throw std::runtime_error("pixel data is shorter than the header claims (" +
                               std::to_string(bv->GetLength()) + " of " + std::to_string(expected) +
                               " bytes; a truncated file?)");
    }
    bytes = reinterpret_cast<const unsigned char *>(bv->GetPointer());
    bigEndian = f.TransferSyntax == "1.2.840.10008.1.2.2";
    if (bigEndian && de.GetVR() == gdcm::VR::OW)
    {
      // GDCM swaps OW data of a big-endian file as 16-bit words; undo it to get the file's byte
      // order, which is then read as words of BitsAllocated (32-bit data came out half-swapped).
      decoded.assign(bv->GetPointer(), bv->GetPointer() + expected);
      for (std::size_t i = 0; i + 1 < decoded.size(); i += 2)
        std::swap(decoded[i], decoded[i + 1]);
      bytes = reinterpret_cast<const unsigned char *>(decoded.data());
    }
  }
  else
  {
    const gdcm::Pixmap & pixmap = reader.GetPixmap();
    const gdcm::PixelFormat & pf = pixmap.GetPixelFormat();
    const uint64_t frames = pixmap.GetNumberOfDimensions() > 2 ? pixmap.GetDimension(2) : 1;
    if (pixmap.GetDimension(0) != f.Columns || pixmap.GetDimension(1) != f.Rows || frames != f.Frames ||
        pf.GetSamplesPerPixel() != 1)
      throw std::runtime_error("GDCM decodes its pixel data to another size than the header states");
    decoded.resize(pixmap.GetBufferLength());
    if (!pixmap.GetBuffer(decoded.data()))
      throw std::runtime_error("GDCM cannot decode its pixel data (" + f.TransferSyntax + ")");
    bits = pf.GetBitsAllocated();
    isSigned = pf.GetPixelRepresentation() == 1;
    const uint64_t expected = bits == 1 ? (pixels + 7) / 8 : pixels * (bits / 8);
    if (decoded.size() < expected || (bits != 1 && bits != 8 && bits != 16 && bits != 32))
      throw std::runtime_error("GDCM decodes its pixel data to an unexpected format");
    bytes = reinterpret_cast<const unsigned char *>(decoded.data());
  }

  const bool swap = bigEndian != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__);
  const uint64_t perFrame = uint64_t{ f.Rows } * f.Columns;
  for (uint64_t k = 0; k < f.Frames; ++k)
  {
    ValueMapping map;
    map.Rescale = !f.Slopes.empty();
    map.Slope = map.Rescale ? f.Slopes[f.Slopes.size() == 1 ? 0 : k] : 1.0;
    map.Intercept = map.Rescale ? f.Intercepts[f.Intercepts.size() == 1 ? 0 : k] : 0.0;
    map.Dose = f.HasDoseGridScaling && f.Modality == "RTDOSE";
    map.DoseGridScaling = f.DoseGridScaling;
    const uint64_t begin = k * perFrame, end = begin + perFrame;
    switch (bits)
    {
      case 1: // pixel i is bit i % 8 of byte i / 8 (pydicom's unpack_bits)
        for (uint64_t i = begin; i < end; ++i)
          out[i] = map(static_cast<double>((bytes[i / 8] >> (i % 8)) & 1u));
        break;
      case 8:
        isSigned ? MapValues<int8_t>(bytes, begin, end, swap, map, out)
                 : MapValues<uint8_t>(bytes, begin, end, swap, map, out);
        break;
      case 16:
        isSigned ? MapValues<int16_t>(bytes, begin, end, swap, map, out)
                 : MapValues<uint16_t>(bytes, begin, end, swap, map, out);
        break;
      default:
        isSigned ? MapValues<int32_t>(bytes, begin, end, swap, map, out)
                 : MapValues<uint32_t>(bytes, begin, end, swap, map, out);
        break;
    }
  }
}

} // namespace io_detail
} // namespace depvr
