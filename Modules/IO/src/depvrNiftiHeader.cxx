// NIfTI-1, NIfTI-2 and Analyze 7.5 headers read by depvr itself, by the rules of nibabel (which
// FSL and SPM share), not by ITK's NiftiImageIO (depvrIOInternal.h; the voxels:
// depvrNiftiReader.cxx). Why not ITK 5.2: it prefers the qform when the two transforms disagree
// (atlases in mricron-data land up to 126 mm off), sets NaN voxels to 0, cannot read NIfTI-2, and
// reads Analyze without SPM's origin and scale factor.
//
// The rules, from nibabel 5 (nifti1.py, analyze.py, spm99analyze.py, spm2analyze.py) and the
// NIfTI-1/2 specifications (nifti1.h, nifti2.h):
// - geometry (RAS, then LPS = diag(-1,-1,1) RAS as ITK): the sform when sform_code > 0, else the
//   qform when qform_code > 0, else the "base" affine (centred, x flipped: shape_zoom_affine);
//   codes outside 0..5 read as 0, qfac other than -1 reads as 1, pixdim as its absolute value;
// - Analyze is SPM2 (nibabel reads any Analyze header so): x flipped, the 1-based origin field
//   when non-zero and inside (-dim, 2 dim), else the centre; scale funused1 (+ funused2), else
//   from glmax/glmin and cal_max/cal_min; an SPM .mat beside the file is not read;
// - scaling in double (NIfTI: scl_slope 0 or not finite means none), then float; NaN and
//   infinite voxels are kept.
#include "depvrIOInternal.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <sys/stat.h>
#include <zlib.h>

namespace depvr
{
namespace io_detail
{
namespace
{
constexpr int kNifti1HeaderBytes = 348;
constexpr int kNifti2HeaderBytes = 540;
constexpr double kShearToleranceCosine = 1e-3; // as CheckGeometry's orthonormality tolerance
constexpr double kDegreesPerRadian = 57.29577951308232;

enum class Family
{
  Nifti1,
  Nifti2,
  Analyze
};

/** A voxel type on disk. */
struct VoxelType
{
  int Code;
  const char * Name;  // ITK's component names (what `info` printed before, from ITK)
  const char * NumPy; // nibabel's names, for messages
  unsigned int Bytes;
};

const VoxelType kVoxelTypes[] = {
  { 2, "unsigned_char", "uint8", 1 },    { 256, "char", "int8", 1 },
  { 4, "short", "int16", 2 },            { 512, "unsigned_short", "uint16", 2 },
  { 8, "int", "int32", 4 },              { 768, "unsigned_int", "uint32", 4 },
  { 1024, "long", "int64", 8 },          { 1280, "unsigned_long", "uint64", 8 },
  { 16, "float", "float32", 4 },         { 64, "double", "float64", 8 },
};

const char *
UnsupportedTypeName(int code)
{
  switch (code)
  {
    case 1: return "binary (1 bit)";
    case 32: return "complex64";
    case 128: return "RGB24";
    case 1536: return "float128";
    case 1792: return "complex128";
    case 2048: return "complex256";
    case 2304: return "RGBA32";
    default: return nullptr;
  }
}

/** The raw header bytes and how to read them. */
class RawHeader
{
public:
  unsigned char Bytes[kNifti2HeaderBytes + 4] = {};
  int Length{ 0 };
  bool Swap{ false };

  template <typename T>
  T
  Get(int at) const
  {
    unsigned char b[sizeof(T)];
    std::memcpy(b, Bytes + at, sizeof(T));
    if (Swap)
      std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  double
  F32(int at) const
  {
    return Get<float>(at);
  }
};

/** The header's fields, as stored (NIfTI-1 and Analyze as float/int16, NIfTI-2 as double/int64). */
struct Fields
{
  bool Single{ false }; // a .nii (magic n+1/n+2), not a header/image pair
  std::array<int64_t, 8> Dim{};
  int DataType{ 0 }, Intent{ 0 };
  double Slope{ 0 }, Inter{ 0 }, VoxOffset{ 0 };
  int SformCode{ 0 }, QformCode{ 0 };
  double Quatern[3] = {}, QOffset[3] = {}, Srow[3][4] = {};
  double GlMax{ 0 }, GlMin{ 0 }, CalMax{ 0 }, CalMin{ 0 }; // Analyze (SPM2's scaling)
  std::vector<int> Origin{ 0, 0, 0 };                      // Analyze (SPM's origin)
};

/** A private view of the layout with what the header's rules need. */
struct Parsed : NiftiLayout
{
  Family Kind{ Family::Nifti1 };
  std::string HeaderPath;
  int Dims{ 3 }; // after dropping trailing singleton axes above the third
  std::array<double, 8> Pixdim{};
  const VoxelType * Type{ nullptr };
};

/** Lower-case name ends: ".img" or ".img.gz" -> the header beside it. */
std::string
SiblingWithExtension(const std::string & path, const std::string & from, const std::string & to)
{
  const std::string p = Lower(path);
  for (const std::string gz : { ".gz", "" })
  {
    if (EndsWith(p, from + gz))
    {
      const std::size_t at = path.size() - from.size() - gz.size();
      std::string ext = path.substr(at, from.size());
      const bool upper = ext[1] >= 'A' && ext[1] <= 'Z';
      std::string replacement = to;
      if (upper)
        std::transform(replacement.begin(), replacement.end(), replacement.begin(), ::toupper);
      const std::string stem = path.substr(0, at) + replacement;
      const std::string gzipped = stem + (upper ? ".GZ" : ".gz");
      for (const std::string & candidate : { stem + path.substr(at + from.size()), stem, gzipped })
      {
        struct stat st;
        if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode))
          return candidate;
      }
      return stem + path.substr(at + from.size());
    }
  }
  return std::string();
}

/** The first bytes of a (possibly gzipped) file: up to the NIfTI-2 header and its extension flag. */
void
ReadRawHeader(const std::string & path, RawHeader & raw)
{
  gzFile f = ::gzopen(path.c_str(), "rb"); // reads plain files as they are
  if (!f)
    throw UserError(path, "cannot be opened");
  raw.Length = ::gzread(f, raw.Bytes, sizeof raw.Bytes);
  ::gzclose(f);
  if (raw.Length < kNifti1HeaderBytes)
    throw UserError(path, "NIfTI header is truncated (" + std::to_string(std::max(raw.Length, 0)) +
                            " bytes, a header has 348)");
}

std::string
ShapeText(const Parsed & p, int dims)
{
  std::string s;
  for (int d = 0; d < dims; ++d)
    s += (d ? "x" : "") + std::to_string(p.Size[d]);
  return s;
}

/** dim[0] and dim[1..], as int64 (NIfTI-2) or int16. */
void
ParseDims(const std::string & path, const std::array<int64_t, 8> & dim, Parsed & p)
{
  if (dim[0] < 1 || dim[0] > 7)
    throw UserError(path, "NIfTI/Analyze dim[0] is " + std::to_string(dim[0]) +
                            ", the number of dimensions must be 1 to 7");
  const int n = static_cast<int>(dim[0]);
  for (int d = 1; d <= n; ++d)
  {
    if (dim[d] == 0)
      throw UserError(path, "is empty (size 0 along axis " + std::to_string(d - 1) + ")");
    if (dim[d] < 0)
      throw UserError(path, "size " + std::to_string(dim[d]) + " along axis " + std::to_string(d - 1) +
                              " is negative");
    p.Size[d - 1] = static_cast<uint64_t>(dim[d]);
  }
  int used = n;
  while (used > 3 && p.Size[used - 1] == 1)
    --used; // (91, 109, 91, 1) is a 3D volume
  if (used < 2)
    throw UserError(path, "has 1 dimension, expected 3 (or 2, or 4)");
  if (used > 4)
    throw UserError(path, "has " + std::to_string(used) + " dimensions (" + ShapeText(p, used) +
                            "), expected a scalar 3D volume or a 4D series (vector or multi-component "
                            "voxels are not read)");
  p.Dims = used;
}

const VoxelType *
ParseDataType(const std::string & path, int code)
{
  for (const VoxelType & t : kVoxelTypes)
    if (t.Code == code)
      return &t;
  const char * name = UnsupportedTypeName(code);
  throw UserError(path, std::string("has ") + (name ? name : "an unknown") + " voxels (datatype " +
                          std::to_string(code) + "); depvr reads scalar integer and float voxels");
}

/** |pixdim| of axis d (nibabel takes the absolute value), refusing zero and non-finite ones: ITK
 * and nibabel repair them to 1, which would place the volume on a grid the file never stated. */
double
Zoom(const std::string & path, const Parsed & p, int d)
{
  const double z = std::abs(p.Pixdim[d + 1]);
  if (d >= p.Dims && (!std::isfinite(z) || z == 0.0))
    return 1.0; // the third axis of a 2D image: nibabel's 1
  if (!std::isfinite(z) || z == 0.0)
  {
    std::ostringstream msg;
    msg << "spacing (pixdim) " << p.Pixdim[d + 1] << " along axis " << d << " is not a positive number";
    throw UserError(path, msg.str());
  }
  return z;
}

void
RequireFinite(const std::string & path, const double * v, int n, const char * what)
{
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      throw UserError(path, std::string("NIfTI orientation (") + what + ") holds a NaN or infinite number");
}

/** nibabel's get_qform: quaternion (b, c, d) with a = sqrt(1 - b^2 - c^2 - d^2), zooms times qfac. */
void
QformAffine(const std::string & path, const Parsed & p, const double quatern[3], const double offset[3],
            double threshold, double out[3][4])
{
  RequireFinite(path, quatern, 3, "qform");
  RequireFinite(path, offset, 3, "qform");
  const long double b = quatern[0], c = quatern[1], d = quatern[2];
  const long double w2 = 1.0L - (b * b + c * c + d * d);
  if (w2 < -threshold)
  {
    std::ostringstream msg;
    msg << "qform quaternion (b, c, d) = (" << quatern[0] << ", " << quatern[1] << ", " << quatern[2]
        << ") is not part of a unit quaternion (b^2 + c^2 + d^2 > 1)";
    throw UserError(path, msg.str());
  }
  const long double a = w2 > 0 ? std::sqrt(w2) : 0.0L;
  const long double n = a * a + b * b + c * c + d * d, s = n > 0 ? 2.0L / n : 0.0L;
  const long double R[3][3] = {
    { 1 - s * (c * c + d * d), s * (b * c - a * d), s * (b * d + a * c) },
    { s * (b * c + a * d), 1 - s * (b * b + d * d), s * (c * d - a * b) },
    { s * (b * d - a * c), s * (c * d + a * b), 1 - s * (b * b + c * c) },
  };
  const double qfac = p.Pixdim[0] == -1.0 ? -1.0 : 1.0;
  const double zoom[3] = { Zoom(path, p, 0), Zoom(path, p, 1), Zoom(path, p, 2) * qfac };
  for (int r = 0; r < 3; ++r)
  {
    for (int k = 0; k < 3; ++k)
      out[r][k] = static_cast<double>(R[r][k]) * zoom[k];
    out[r][3] = offset[r];
  }
}

/** nibabel's shape_zoom_affine (x flipped) with a translation from the SPM origin or the centre. */
void
CentredAffine(const std::string & path, const Parsed & p, const double centre[3], double out[3][4])
{
  for (int r = 0; r < 3; ++r)
  {
    const double z = (r < p.Dims ? Zoom(path, p, r) : 1.0) * (r == 0 ? -1.0 : 1.0);
    for (int k = 0; k < 3; ++k)
      out[r][k] = r == k ? z : 0.0;
    out[r][3] = -centre[r] * z;
  }
}

/** Where the corners of the grid land under two affines: largest distance in mm, and in voxels of
 * the first (mm over the smallest column length). */
void
CornerDifference(const Parsed & p, const double a[3][4], const double b[3][4], double & mm, double & voxels)
{
  mm = 0.0;
  for (int corner = 0; corner < 8; ++corner)
  {
    double idx[3];
    for (int d = 0; d < 3; ++d)
      idx[d] = (corner >> d & 1) ? static_cast<double>(p.Size[d] - 1) : 0.0;
    double sq = 0.0;
    for (int r = 0; r < 3; ++r)
    {
      double pa = a[r][3], pb = b[r][3];
      for (int k = 0; k < 3; ++k)
      {
        pa += a[r][k] * idx[k];
        pb += b[r][k] * idx[k];
      }
      sq += (pa - pb) * (pa - pb);
    }
    mm = std::max(mm, std::sqrt(sq));
  }
  double smallest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k)
    smallest = std::min(smallest, std::sqrt(a[0][k] * a[0][k] + a[1][k] * a[1][k] + a[2][k] * a[2][k]));
  voxels = smallest > 0 ? mm / smallest : std::numeric_limits<double>::infinity();
}

/** Which family the header is, its byte order and its fields; refuses what is no volume. */
void
ReadFields(const std::string & path, Parsed & p, Fields & f)
{
  p.HeaderPath = path;
  const std::string lower = Lower(path);
  if (EndsWith(lower, ".img") || EndsWith(lower, ".img.gz"))
  {
    p.HeaderPath = SiblingWithExtension(path, ".img", ".hdr");
    struct stat st;
    if (::stat(p.HeaderPath.c_str(), &st) != 0)
      throw UserError(path, "its header file '" + p.HeaderPath + "' is missing");
  }
  RawHeader raw;
  ReadRawHeader(p.HeaderPath, raw);
  int32_t sizeofHdr = raw.Get<int32_t>(0);
  if (sizeofHdr != kNifti1HeaderBytes && sizeofHdr != kNifti2HeaderBytes)
  {
    raw.Swap = true;
    sizeofHdr = raw.Get<int32_t>(0);
  }
  if (sizeofHdr != kNifti1HeaderBytes && sizeofHdr != kNifti2HeaderBytes)
  {
    throw UserError(path, "is not a NIfTI-1, NIfTI-2 or Analyze 7.5 file (sizeof_hdr is " +
                            std::to_string(raw.Get<int32_t>(0)) + ", expected 348 or 540)");
  }
  p.Swap = raw.Swap;
  const unsigned char * b = raw.Bytes;
  if (sizeofHdr == kNifti2HeaderBytes)
  {
    if (raw.Length < kNifti2HeaderBytes)
      throw UserError(path, "NIfTI-2 header is truncated (" + std::to_string(raw.Length) + " of 540 bytes)");
    if (std::memcmp(b + 4, "n+2\0", 4) != 0 && std::memcmp(b + 4, "ni2\0", 4) != 0)
      throw UserError(path, "has a NIfTI-2 header size but not its magic ('n+2' or 'ni2')");
    p.Kind = Family::Nifti2;
    f.Single = b[5] == '+';
    f.DataType = raw.Get<int16_t>(12);
    for (int d = 0; d < 8; ++d)
      f.Dim[d] = raw.Get<int64_t>(16 + 8 * d);
    for (int d = 0; d < 8; ++d)
      p.Pixdim[d] = raw.Get<double>(104 + 8 * d);
    const int64_t offset = raw.Get<int64_t>(168);
    f.VoxOffset = static_cast<double>(offset);
    f.Slope = raw.Get<double>(176);
    f.Inter = raw.Get<double>(184);
    f.QformCode = raw.Get<int32_t>(344);
    f.SformCode = raw.Get<int32_t>(348);
    for (int i = 0; i < 3; ++i)
    {
      f.Quatern[i] = raw.Get<double>(352 + 8 * i);
      f.QOffset[i] = raw.Get<double>(376 + 8 * i);
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        f.Srow[r][c] = raw.Get<double>(400 + 32 * r + 8 * c);
    f.Intent = raw.Get<int32_t>(504);
  }
  else
  {
    const bool nifti = std::memcmp(b + 344, "n+1\0", 4) == 0 || std::memcmp(b + 344, "ni1\0", 4) == 0;
    p.Kind = nifti ? Family::Nifti1 : Family::Analyze;
    f.Single = nifti && b[345] == '+';
    f.DataType = raw.Get<int16_t>(70);
    for (int d = 0; d < 8; ++d)
      f.Dim[d] = raw.Get<int16_t>(40 + 2 * d);
    for (int d = 0; d < 8; ++d)
      p.Pixdim[d] = raw.F32(76 + 4 * d);
    f.VoxOffset = raw.F32(108);
    f.Slope = raw.F32(112);
    f.Inter = raw.F32(116);
    if (!nifti) // Analyze 7.5: SPM2's fields where NIfTI-1 has its transforms
    {
      f.GlMax = raw.Get<int32_t>(140), f.GlMin = raw.Get<int32_t>(144);
      f.CalMax = raw.F32(124), f.CalMin = raw.F32(128);
      f.Origin = { raw.Get<int16_t>(253), raw.Get<int16_t>(255), raw.Get<int16_t>(257) }; // hist.originator
    }
    else
    {
      f.Intent = raw.Get<int16_t>(68);
      f.QformCode = raw.Get<int16_t>(252);
      f.SformCode = raw.Get<int16_t>(254);
      for (int i = 0; i < 3; ++i)
      {
        f.Quatern[i] = raw.F32(256 + 4 * i);
        f.QOffset[i] = raw.F32(268 + 4 * i);
      }
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c)
          f.Srow[r][c] = raw.F32(280 + 16 * r + 4 * c);
    }
  }
  const bool singleName = EndsWith(lower, ".nii") || EndsWith(lower, ".nii.gz");
  if (singleName && !f.Single)
  {
    throw UserError(path, p.Kind == Family::Analyze
                            ? "is not a NIfTI file (no 'n+1' or 'n+2' magic)"
                            : "has the magic of a header/image pair ('ni1' or 'ni2') in a single .nii file");
  }
  if (p.Kind != Family::Analyze && f.Intent >= 3000 && f.Intent < 3100)
  {
    throw UserError(path, "is a CIFTI-2 file (intent code " + std::to_string(f.Intent) +
                            ": surface or connectivity data, not a volume)");
  }
  ParseDims(path, f.Dim, p);
  p.Type = ParseDataType(path, f.DataType);
}

/** Where the voxels are: after the header in a single file, in the .img beside a pair's .hdr
 * (vox_offset counts there too, as nibabel and the specification read it). */
void
Locate(const std::string & path, const Fields & f, Parsed & p)
{
  const std::string lower = Lower(path);
  const bool namedImage = EndsWith(lower, ".img") || EndsWith(lower, ".img.gz");
  if (!(f.VoxOffset >= 0.0 && f.VoxOffset < 1.8e19))
    throw UserError(path, "vox_offset is not a valid byte offset");
  p.Offset = static_cast<uint64_t>(f.VoxOffset);
  if (f.Single)
  {
    p.DataPath = p.HeaderPath;
    const uint64_t minimum = p.Kind == Family::Nifti2 ? 544 : 352;
    // nibabel's fix of a vox_offset inside the header; 0 too (nibabel would read the header itself
    // as voxels there, ITK starts after it).
    p.Offset = std::max(p.Offset, minimum);
  }
  else
  {
    p.DataPath = namedImage ? path : SiblingWithExtension(p.HeaderPath, ".hdr", ".img");
    if (p.DataPath.empty())
      throw UserError(path, "is a header/image pair's header but not named .hdr (its .img cannot be found)");
  }
}

/** Values: value = slope * stored + intercept, in double (nibabel's get_slope_inter). */
void
ChooseScaling(const std::string & path, const Fields & f, const Parsed & p, VolumeHeader & h)
{
  h.ScalingFrom = "none";
  if (p.Kind != Family::Analyze)
  {
    if (f.Slope != 0.0 && std::isfinite(f.Slope))
    {
      if (!std::isfinite(f.Inter))
        throw UserError(path, "scl_slope is valid but scl_inter is not finite (nibabel refuses it too)");
      h.ScalingFrom = "scl_slope";
      h.Slope = f.Slope;
      h.Intercept = f.Inter;
    }
  }
  else
  {
    const double glmax = f.GlMax, glmin = f.GlMin, calmax = f.CalMax, calmin = f.CalMin;
    if (f.Slope != 0.0 && std::isfinite(f.Slope)) // funused1, funused2 (SPM2's spm_vol_ana.m)
    {
      h.ScalingFrom = "funused1";
      h.Slope = f.Slope;
      h.Intercept = std::isfinite(f.Inter) ? f.Inter : 0.0;
    }
    else if (glmax - glmin != 0.0 && static_cast<float>(calmax - calmin) != 0.0f)
    {
      h.ScalingFrom = "glmax/cal_max";
      h.Slope = static_cast<float>(calmax - calmin) / (glmax - glmin);
      h.Intercept = calmin - h.Slope * glmin;
    }
  }
}

/** The RAS affine by nibabel's rule: sform, qform, base (NIfTI); SPM origin or centre (Analyze). */
void
ChooseAffine(const std::string & path, const Fields & f, Parsed & p, VolumeHeader & h)
{
  const auto validCode = [](int code) { return code >= 0 && code <= 5 ? code : 0; };
  if (p.Kind == Family::Analyze)
  {
    h.SpmOrigin = f.Origin;
    const std::vector<int> & origin = h.SpmOrigin;
    bool inside = origin[0] || origin[1] || origin[2];
    for (int d = 0; d < 3; ++d)
    {
      const double n = static_cast<double>(p.Size[d]);
      inside = inside && origin[d] > -n && origin[d] < 2 * n;
    }
    double centre[3];
    for (int d = 0; d < 3; ++d)
      centre[d] = inside ? origin[d] - 1.0 : (static_cast<double>(p.Size[d]) - 1.0) / 2.0;
    h.AffineFrom = inside ? "spm-origin" : "image-centre";
    CentredAffine(path, p, centre, p.Affine);
  }
  else
  {
    h.SformCode = validCode(f.SformCode);
    h.QformCode = validCode(f.QformCode);
    double qform[3][4] = {};
    bool haveQform = false;
    if (h.QformCode > 0)
    {
      try
      {
        // nibabel's quaternion_threshold: 3 epsilons of the header's float type.
        const double threshold = 3.0 * (p.Kind == Family::Nifti2 ? std::numeric_limits<double>::epsilon()
                                                                 : std::numeric_limits<float>::epsilon());
        QformAffine(path, p, f.Quatern, f.QOffset, threshold, qform);
        haveQform = true;
      }
      catch (const UserError &)
      {
        if (h.SformCode == 0)
          throw; // the qform is the transform used: its problem is the file's
      }
    }
    if (h.SformCode > 0)
    {
      RequireFinite(path, &f.Srow[0][0], 12, "sform");
      std::memcpy(p.Affine, f.Srow, sizeof f.Srow);
      h.AffineFrom = "sform";
      if (haveQform)
        CornerDifference(p, p.Affine, qform, h.SformQformDifferenceMM, h.SformQformDifferenceVoxels);
    }
    else if (haveQform)
    {
      std::memcpy(p.Affine, qform, sizeof qform);
      h.AffineFrom = "qform";
    }
    else
    {
      double centre[3];
      for (int d = 0; d < 3; ++d)
        centre[d] = (static_cast<double>(p.Size[d]) - 1.0) / 2.0;
      CentredAffine(path, p, centre, p.Affine);
      h.AffineFrom = "base";
    }
  }
}

/** The ITK geometry of the affine, checked: LPS columns; spacing = their lengths, direction =
 * their unit vectors; a sheared affine refused. */
void
FillHeader(const std::string & path, Parsed & p, VolumeHeader & h)
{
  if (p.Dims == 2)
  {
    // A 2D image is read as one slice of a 3D volume: a third column of zeros (a 2D sform) becomes
    // the unit normal of the slice.
    const double(&m)[3][4] = p.Affine;
    if (m[0][2] == 0.0 && m[1][2] == 0.0 && m[2][2] == 0.0)
    {
      double n[3] = { m[1][0] * m[2][1] - m[2][0] * m[1][1], m[2][0] * m[0][1] - m[0][0] * m[2][1],
                      m[0][0] * m[1][1] - m[1][0] * m[0][1] };
      const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (int r = 0; r < 3 && length > 0; ++r)
        p.Affine[r][2] = n[r] / length;
    }
  }

  const double flip[3] = { -1.0, -1.0, 1.0 };
  double spacing[3], direction[3][3];
  for (int k = 0; k < 3; ++k)
  {
    double sq = 0.0;
    for (int r = 0; r < 3; ++r)
      sq += p.Affine[r][k] * p.Affine[r][k];
    spacing[k] = std::sqrt(sq);
    for (int r = 0; r < 3; ++r)
      direction[r][k] = spacing[k] > 0 ? flip[r] * p.Affine[r][k] / spacing[k] : 0.0;
  }
  const bool columns = spacing[0] > 0 && spacing[1] > 0 && spacing[2] > 0; // else CheckGeometry says why
  if (columns && std::isfinite(spacing[0] + spacing[1] + spacing[2]))
  {
    for (int a = 0; a < 3; ++a)
      for (int c = a + 1; c < 3; ++c)
      {
        double dot = 0.0;
        for (int r = 0; r < 3; ++r)
          dot += direction[r][a] * direction[r][c];
        if (std::abs(dot) > kShearToleranceCosine)
        {
          std::ostringstream msg;
          msg.precision(4);
          msg << "the " << h.AffineFrom << " is sheared (index axes " << a << " and " << c << " meet at "
              << std::acos(std::max(-1.0, std::min(1.0, dot))) * kDegreesPerRadian
              << " degrees, not 90); depvr reads rotations and voxel sizes only: resample the file first";
          throw UserError(path, msg.str());
        }
      }
  }

  h.Path = path;
  h.Format = p.Kind == Family::Nifti1 ? "NIfTI-1" : p.Kind == Family::Nifti2 ? "NIfTI-2" : "Analyze 7.5";
  h.PixelType = p.Type->Name;
  h.Components = 1;
  h.ComponentBytes = p.Type->Bytes;
  h.Dimensions = static_cast<unsigned int>(p.Dims);
  h.Size.assign(p.Size.begin(), p.Size.begin() + p.Dims);
  h.Spacing.assign(h.Dimensions, 1.0);
  h.Origin.assign(h.Dimensions, 0.0);
  h.Direction.assign(h.Dimensions, std::vector<double>(h.Dimensions, 0.0));
  for (unsigned int d = 0; d < h.Dimensions; ++d)
    h.Direction[d][d] = 1.0;
  for (unsigned int r = 0; r < std::min(3u, h.Dimensions); ++r)
  {
    h.Spacing[r] = spacing[r];
    h.Origin[r] = flip[r] * p.Affine[r][3];
    for (unsigned int c = 0; c < std::min(3u, h.Dimensions); ++c)
      h.Direction[r][c] = direction[r][c];
  }
  if (h.Dimensions == 4)
  {
    const double t = std::abs(p.Pixdim[4]);
    h.Spacing[3] = std::isfinite(t) && t > 0 ? t : 1.0;
  }
  h.Frames = h.Dimensions == 4 ? h.Size[3] : 1;
  CheckGeometry(h);
  if (h.Dimensions == 2)
  {
    // A 2D image is read as one slice of a 3D volume: the third axis must still be a direction.
    bool ok = spacing[2] > 0 && std::isfinite(spacing[2]);
    for (int c = 0; c < 2 && ok; ++c)
      ok = std::abs(direction[0][c] * direction[0][2] + direction[1][c] * direction[1][2] +
                    direction[2][c] * direction[2][2]) <= kShearToleranceCosine;
    if (!ok)
      throw UserError(path, "the third column of the " + h.AffineFrom +
                              " is not a direction (zero, or not perpendicular)");
  }
}

/** The header of path: its family, byte order, shape, type, scaling and geometry. */
void
Parse(const std::string & path, VolumeHeader & h, Parsed & p)
{
  CheckReadableFile(path);
  Fields f;
  ReadFields(path, p, f);
  Locate(path, f, p);
  ChooseScaling(path, f, p, h);
  ChooseAffine(path, f, p, h);
  FillHeader(path, p, h);
  p.DataType = p.Type->Code;
  p.TypeBytes = p.Type->Bytes;
  p.TypeName = p.Type->NumPy;
}
} // namespace

bool
IsGzipFile(const std::string & path)
{
  unsigned char magic[2] = { 0, 0 };
  FILE * f = std::fopen(path.c_str(), "rb");
  if (!f)
    return false;
  const std::size_t got = std::fread(magic, 1, 2, f);
  std::fclose(f);
  return got == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
}

bool
IsNiftiFamilyFile(const std::string & path)
{
  const std::string p = Lower(path);
  for (const char * ext : { ".nii", ".nii.gz", ".hdr", ".hdr.gz", ".img", ".img.gz", ".nia" })
    if (EndsWith(p, ext))
      return true;
  for (const char * ext : { ".nrrd", ".nhdr", ".mha", ".mhd" })
    if (EndsWith(p, ext))
      return false;
  // Another name: a NIfTI-1/2 single file by its magic.
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    return false;
  RawHeader raw;
  gzFile f = ::gzopen(path.c_str(), "rb");
  if (!f)
    return false;
  raw.Length = ::gzread(f, raw.Bytes, sizeof raw.Bytes);
  ::gzclose(f);
  return (raw.Length >= kNifti1HeaderBytes && std::memcmp(raw.Bytes + 344, "n+1\0", 4) == 0) ||
         (raw.Length >= kNifti2HeaderBytes && std::memcmp(raw.Bytes + 4, "n+2\0", 4) == 0);
}

VolumeHeader
ParseNiftiHeader(const std::string & path, NiftiLayout & layout)
{
  VolumeHeader h;
  Parsed p;
  Parse(path, h, p);
  layout = p;
  return h;
}

} // namespace io_detail
} // namespace depvr
