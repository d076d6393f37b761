#ifndef depvrCorpusTesting_h
#define depvrCorpusTesting_h

// The corpus harness of issue 20: depvr's reader against what nibabel and pydicom read from the
// files Debian ships (Testing/corpus/depvr_corpus_expected.py writes the records; its docstring
// gives their fields). One test case per kind of file calls RunCorpus with the kinds it covers;
// the comparison of a record with what ReadVolume returned is shared.
#include "depvrVolumeIO.h"
#include "nlohmann/json.hpp"
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace depvr
{
namespace testing
{
/** The records file: $DEPVR_CORPUS_EXPECTED, else the fixture's output in the build tree. */
inline std::string
CorpusExpectedPath()
{
  const char * env = std::getenv("DEPVR_CORPUS_EXPECTED");
  if (env && *env)
    return env;
#ifdef DEPVR_CORPUS_EXPECTED
  return DEPVR_CORPUS_EXPECTED;
#else
  return "Testing/corpus/expected.json";
#endif
}

/** Throws std::runtime_error when the file is missing or not JSON (the fixture did not run). */
inline nlohmann::json
LoadCorpus(const std::string & path = CorpusExpectedPath())
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + " is missing: run depvr.corpus.ExpectedFromNibabelAndPydicom first");
  return nlohmann::json::parse(in);
}

/** A number of the records: "nan", "inf" and "-inf" are strings there (JSON has none). */
inline double
CorpusNumber(const nlohmann::json & v)
{
  if (v.is_string())
  {
    const std::string s = v.get<std::string>();
    if (s == "nan")
      return std::numeric_limits<double>::quiet_NaN();
    return s == "-inf" ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  }
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

/** Tolerances: geometry in mm (and direction cosines), values relative to max(1, |value|). The
 * reference computes in float64, depvr stores float: one float rounding (6e-8) per value, and
 * the mean of millions of them. */
struct CorpusTolerance
{
  double Geometry{ 1e-4 };
  double Value{ 1e-6 };
  double Statistic{ 1e-5 };
};

inline bool
Near(double got, double expected, double relative)
{
  if (std::isnan(expected))
    return std::isnan(got);
  if (std::isinf(expected))
    return got == expected;
  return std::abs(got - expected) <= relative * std::max(1.0, std::abs(expected));
}

/** What differs between a record (status "image") and the volume read; empty when nothing.
 * Geometry where the record has it (pydicom places a DICOM slice only with position, orientation
 * and pixel spacing; a secondary capture may have the pixel spacing alone), values when
 * withValues (not for a file the reference cannot decode). */
inline std::vector<std::string>
CompareWithRecord(const nlohmann::json & r, const VolumeHeader & h, const VolumeType * v,
                  const CorpusTolerance & tolerance = CorpusTolerance(), bool withValues = true)
{
  std::vector<std::string> diffs;
  auto say = [&diffs](const std::string & what, double got, double expected) {
    std::ostringstream s;
    s.precision(10);
    s << what << " " << got << ", expected " << expected;
    diffs.push_back(s.str());
  };
  const auto size = v->GetLargestPossibleRegion().GetSize();
  const auto & shape = r.at("shape");
  for (unsigned int d = 0; d < 3; ++d)
  {
    const double expected = d < shape.size() ? shape[d].get<double>() : 1.0;
    if (static_cast<double>(size[d]) != expected)
      say("size[" + std::to_string(d) + "]", static_cast<double>(size[d]), expected);
  }
  // A DICOM file's frames are the slices of its volume (the third axis, compared above).
  const bool dicom = r.at("kind").get<std::string>().rfind("dicom", 0) == 0;
  if (!dicom && r.contains("frames") && static_cast<double>(h.Frames) != r["frames"].get<double>())
    say("frames", static_cast<double>(h.Frames), r["frames"].get<double>());
  if (!diffs.empty())
    return diffs; // the rest would only repeat it
  const nlohmann::json pixelSpacing = r.value("pixel_spacing", nlohmann::json::array());
  if (!r.contains("spacing") && pixelSpacing.size() == 2) // (between rows, between columns)
  {
    for (unsigned int d = 0; d < 2; ++d)
    {
      if (std::abs(v->GetSpacing()[d] - pixelSpacing[1 - d].get<double>()) > tolerance.Geometry)
        say("spacing[" + std::to_string(d) + "] (PixelSpacing)", v->GetSpacing()[d],
            pixelSpacing[1 - d].get<double>());
    }
  }
  for (unsigned int d = 0; d < 3 && r.contains("spacing"); ++d)
  {
    const std::string axis = "[" + std::to_string(d) + "]";
    const double spacing = CorpusNumber(r.at("spacing")[d]);
    if (!std::isnan(spacing) && std::abs(v->GetSpacing()[d] - spacing) > tolerance.Geometry)
      say("spacing" + axis, v->GetSpacing()[d], spacing);
    const double origin = CorpusNumber(r.at("origin")[d]);
    if (!(std::abs(v->GetOrigin()[d] - origin) <= tolerance.Geometry))
      say("origin" + axis + " (LPS mm)", v->GetOrigin()[d], origin);
    for (unsigned int c = 0; c < 3; ++c)
    {
      const double cosine = CorpusNumber(r.at("direction")[d][c]);
      if (!(std::abs(v->GetDirection()(d, c) - cosine) <= tolerance.Geometry))
        say("direction" + axis + "[" + std::to_string(c) + "]", v->GetDirection()(d, c), cosine);
    }
  }
  if (!withValues)
    return diffs;
  const auto & values = r.at("values");
  const float * data = v->GetBufferPointer();
  const std::size_t n = v->GetLargestPossibleRegion().GetNumberOfPixels();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0.0;
  std::size_t finite = 0, nan = 0, inf = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double x = data[i];
    if (std::isnan(x))
      ++nan;
    else if (std::isinf(x))
      ++inf;
    else
    {
      lo = std::min(lo, x), hi = std::max(hi, x), sum += x;
      ++finite;
    }
  }
  if (static_cast<double>(nan) != values.value("nan", 0.0))
    say("NaN voxels", static_cast<double>(nan), values.value("nan", 0.0));
  if (static_cast<double>(inf) != values.value("inf", 0.0))
    say("infinite voxels", static_cast<double>(inf), values.value("inf", 0.0));
  if (finite > 0 && !values.at("min").is_null())
  {
    if (!Near(lo, CorpusNumber(values["min"]), tolerance.Statistic))
      say("minimum", lo, CorpusNumber(values["min"]));
    if (!Near(hi, CorpusNumber(values["max"]), tolerance.Statistic))
      say("maximum", hi, CorpusNumber(values["max"]));
    if (!Near(sum / static_cast<double>(finite), CorpusNumber(values["mean"]), tolerance.Statistic))
      say("mean", sum / static_cast<double>(finite), CorpusNumber(values["mean"]));
  }
  for (const auto & s : values.at("samples"))
  {
    VolumeType::IndexType index;
    for (unsigned int d = 0; d < 3; ++d)
      index[d] = s.at("index")[d].get<long>();
    const double expected = CorpusNumber(s.at("value"));
    const double got = v->GetPixel(index);
    if (!Near(got, expected, tolerance.Value))
    {
      std::ostringstream voxel;
      voxel << "voxel (" << index[0] << ", " << index[1] << ", " << index[2] << ")";
      say(voxel.str(), got, expected);
    }
  }
  return diffs;
}

/** The outcome of the records of one kind. */
struct CorpusCounts
{
  int Identical{ 0 };        // status "image", read with the same geometry and values
  int RefusedAsExpected{ 0 }; // status "skip" (the reference cannot read it either), refused in one line
  int RefusedWithReason{ 0 }; // status "image", refused in one line where refusalAllowed says it may be
  int ReadWithoutValues{ 0 }; // status "skip" where readAllowed says depvr may read it (the reference
                              // lacks a decoder): read with the record's shape and geometry
  std::vector<std::string> Failures; // "path: what"
};

/** The path of a record, for messages: without the roots the records name. */
inline std::string
ShortName(const nlohmann::json & r)
{
  const std::string path = r.at("path").get<std::string>();
  return r.contains("series_uid") ? path + " (series " + r["series_uid"].get<std::string>() + ")" : path;
}

/** Reads every record whose kind `select` accepts with `read` (ReadVolume, or what a DICOM case
 * needs), and compares. refusalAllowed returns why a record of status "image" may be refused
 * (empty: it may not); readAllowed, whether a record of status "skip" may be read (then its
 * shape and geometry must agree). A refusal must be a UserError of one line; anything else thrown
 * fails. */
inline CorpusCounts
RunCorpus(const nlohmann::json & corpus, const std::function<bool(const nlohmann::json &)> & select,
          const std::function<VolumeType::Pointer(const nlohmann::json &, VolumeHeader &)> & read,
          const std::function<std::string(const nlohmann::json &)> & refusalAllowed,
          const std::function<bool(const nlohmann::json &)> & readAllowed = nullptr,
          const CorpusTolerance & tolerance = CorpusTolerance())
{
  CorpusCounts counts;
  for (const auto & r : corpus.at("records"))
  {
    if (!select(r))
      continue;
    const bool image = r.at("status") == "image";
    const std::string name = ShortName(r);
    VolumeHeader h;
    VolumeType::Pointer v;
    std::string refusal;
    try
    {
      v = read(r, h);
    }
    catch (const UserError & e)
    {
      refusal = e.what();
      if (refusal.find('\n') != std::string::npos)
      {
        counts.Failures.push_back(name + ": refused in more than one line: " + refusal);
        continue;
      }
    }
    catch (const std::exception & e)
    {
      counts.Failures.push_back(name + ": not a UserError: " + e.what());
      continue;
    }
    if (!image && refusal.empty() && readAllowed && readAllowed(r))
    {
      const std::vector<std::string> diffs = CompareWithRecord(r, h, v, tolerance, false);
      std::string all;
      for (const auto & d : diffs)
        all += (all.empty() ? "" : "; ") + d;
      if (diffs.empty())
        ++counts.ReadWithoutValues;
      else
        counts.Failures.push_back(name + ": " + all);
      continue;
    }
    if (!image)
    {
      if (refusal.empty())
        counts.Failures.push_back(name + ": read, but the reference cannot (" + r.value("reason", "") + ")");
      else
        ++counts.RefusedAsExpected;
      continue;
    }
    if (!refusal.empty())
    {
      const std::string allowed = refusalAllowed(r);
      if (allowed.empty())
        counts.Failures.push_back(name + ": refused (" + refusal + "), but the reference reads it");
      else
        ++counts.RefusedWithReason;
      continue;
    }
    const std::vector<std::string> diffs = CompareWithRecord(r, h, v, tolerance);
    if (diffs.empty())
    {
      ++counts.Identical;
      continue;
    }
    std::string all;
    for (const auto & d : diffs)
      all += (all.empty() ? "" : "; ") + d;
    counts.Failures.push_back(name + ": " + all);
  }
  return counts;
}

inline std::string
Summary(const std::string & kind, const CorpusCounts & c)
{
  std::ostringstream s;
  s << kind << ": read identically " << c.Identical << ", refused as the reference is (skip) "
    << c.RefusedAsExpected << ", refused with a reason " << c.RefusedWithReason;
  if (c.ReadWithoutValues > 0)
    s << ", read with the same shape and geometry where the reference has no decoder " << c.ReadWithoutValues;
  s << ", failed " << c.Failures.size();
  return s.str();
}

} // namespace testing
} // namespace depvr

#endif
