// Issue 20, DICOM: depvr reads the DICOM files and series of Debian's python3-pydicom and
// python3-nibabel test data as pydicom does, or refuses them in one line; none crashes it. The
// records come from Testing/corpus/depvr_corpus_expected.py (ctest fixture "corpus": pydicom,
// never depvr's reader). Each case lists every file that fails and prints the counts.
#include "depvrCommandLineTesting.h"
#include "depvrVolumeIO.h"
#include "nlohmann/json.hpp"
#include "gtest/gtest.h"
#include <cmath>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <iostream>
#include <limits>
#include <spawn.h>
#include <sys/wait.h>
#include <zlib.h>

extern char ** environ;

using namespace depvr;
using depvr::testing::Result;
using depvr::testing::RunCommand;
using depvr::testing::TempDir;
using Json = nlohmann::json;

namespace
{
/** The records file: $DEPVR_CORPUS_EXPECTED, else the fixture's output in the build tree. */
Json
LoadRecords()
{
  const char * env = std::getenv("DEPVR_CORPUS_EXPECTED");
  const std::string path = env && *env ? env : DEPVR_CORPUS_EXPECTED;
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + " is missing: run the ctest fixture depvr.corpus.ExpectedFromNibabelAndPydicom");
  return Json::parse(in);
}

/** A number of the records ("nan", "inf", "-inf" are strings; null is NaN). */
double
Number(const Json & v)
{
  if (v.is_string())
  {
    const std::string s = v.get<std::string>();
    return s == "nan" ? std::numeric_limits<double>::quiet_NaN()
                      : (s == "-inf" ? -1.0 : 1.0) * std::numeric_limits<double>::infinity();
  }
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

// Geometry in mm and direction cosines; values relative to max(1, |value|): the reference
// computes in float64, depvr stores float (one rounding, 6e-8).
constexpr double kGeometryTolerance = 1e-4;
constexpr double kValueTolerance = 1e-6;
constexpr double kStatisticTolerance = 1e-5;

bool
Near(double got, double expected, double relative)
{
  return std::abs(got - expected) <= relative * std::max(1.0, std::abs(expected));
}

/** What differs between a record and the volume read (empty: nothing). Geometry only where the
 * record has it (pydicom places a slice only with position, orientation and pixel spacing; a
 * single slice states no z spacing), values only when withValues. */
std::vector<std::string>
Differences(const Json & r, const VolumeType * v, bool withValues)
{
  std::vector<std::string> diffs;
  auto say = [&diffs](const std::string & what, double got, double expected) {
    std::ostringstream s;
    s.precision(10);
    s << what << " " << got << ", expected " << expected;
    diffs.push_back(s.str());
  };
  const auto size = v->GetLargestPossibleRegion().GetSize();
  for (unsigned int d = 0; d < 3; ++d)
  {
    if (static_cast<double>(size[d]) != r.at("shape")[d].get<double>())
      say("size[" + std::to_string(d) + "]", static_cast<double>(size[d]), r["shape"][d].get<double>());
  }
  if (!diffs.empty())
    return diffs;
  if (r.contains("spacing"))
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      const std::string axis = "[" + std::to_string(d) + "]";
      const double spacing = Number(r["spacing"][d]);
      if (!std::isnan(spacing) && std::abs(v->GetSpacing()[d] - spacing) > kGeometryTolerance)
        say("spacing" + axis, v->GetSpacing()[d], spacing);
      if (std::abs(v->GetOrigin()[d] - Number(r["origin"][d])) > kGeometryTolerance)
        say("origin" + axis, v->GetOrigin()[d], Number(r["origin"][d]));
      for (unsigned int c = 0; c < 3; ++c)
      {
        if (std::abs(v->GetDirection()(d, c) - Number(r["direction"][d][c])) > kGeometryTolerance)
          say("direction" + axis + "[" + std::to_string(c) + "]", v->GetDirection()(d, c),
              Number(r["direction"][d][c]));
      }
    }
  }
  else if (r.value("pixel_spacing", Json::array()).size() == 2)
  {
    // No position or orientation, but a pixel spacing (a secondary capture): it still holds.
    const Json & ps = r["pixel_spacing"];
    if (std::abs(v->GetSpacing()[0] - ps[1].get<double>()) > kGeometryTolerance)
      say("spacing[0] (PixelSpacing)", v->GetSpacing()[0], ps[1].get<double>());
    if (std::abs(v->GetSpacing()[1] - ps[0].get<double>()) > kGeometryTolerance)
      say("spacing[1] (PixelSpacing)", v->GetSpacing()[1], ps[0].get<double>());
  }
  if (!withValues)
    return diffs;
  const Json & values = r.at("values");
  const float * data = v->GetBufferPointer();
  const std::size_t n = v->GetLargestPossibleRegion().GetNumberOfPixels();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    lo = std::min<double>(lo, data[i]);
    hi = std::max<double>(hi, data[i]);
    sum += data[i];
  }
  if (!Near(lo, Number(values.at("min")), kStatisticTolerance))
    say("minimum", lo, Number(values["min"]));
  if (!Near(hi, Number(values.at("max")), kStatisticTolerance))
    say("maximum", hi, Number(values["max"]));
  if (!Near(sum / static_cast<double>(n), Number(values.at("mean")), kStatisticTolerance))
    say("mean", sum / static_cast<double>(n), Number(values["mean"]));
  for (const auto & s : values.at("samples"))
  {
    VolumeType::IndexType index;
    for (unsigned int d = 0; d < 3; ++d)
      index[d] = s.at("index")[d].get<long>();
    if (!Near(v->GetPixel(index), Number(s.at("value")), kValueTolerance))
      say("voxel (" + std::to_string(index[0]) + ", " + std::to_string(index[1]) + ", " + std::to_string(index[2]) +
            ")",
          v->GetPixel(index), Number(s["value"]));
  }
  return diffs;
}

/** A .gz record decompressed to a temporary file (depvr, like GDCM, reads no gzip). */
std::string
Decompressed(const std::string & path)
{
  const std::string out =
    TempDir() + "/" + path.substr(path.find_last_of('/') + 1, path.size() - path.find_last_of('/') - 4);
  gzFile in = ::gzopen(path.c_str(), "rb");
  std::ofstream o(out, std::ios::binary);
  char buffer[1 << 16];
  int n;
  while (in && (n = ::gzread(in, buffer, sizeof buffer)) > 0)
    o.write(buffer, n);
  if (in)
    ::gzclose(in);
  return out;
}

/** A folder of symbolic links to a series' files only. */
std::string
SeriesFolder(const Json & r)
{
  const std::string dir = TempDir();
  for (const auto & f : r.at("files"))
  {
    const std::string name = f.get<std::string>();
    if (::symlink((r.at("path").get<std::string>() + "/" + name).c_str(), (dir + "/" + name).c_str()) != 0)
      throw std::runtime_error("cannot link " + name);
  }
  return dir;
}

struct Counts
{
  int Identical{ 0 };            // the reference reads it: same shape, geometry and values
  int RefusedWithReason{ 0 };    // the reference reads it, depvr refuses it in one line (colour images)
  int RefusedLikeReference{ 0 }; // the reference cannot read it either: refused in one line
  int ReadUnverified{ 0 };       // pydicom lacks the decoder (JPEG, JPEG 2000, JPEG-LS): same shape and
                                 // geometry, values not checked
  std::vector<std::string> Failures;
};

std::string
Summary(const std::string & kind, const Counts & c)
{
  std::ostringstream s;
  s << kind << ": read identically " << c.Identical << ", refused with a reason (pydicom reads them) "
    << c.RefusedWithReason << ", refused as pydicom refuses them " << c.RefusedLikeReference
    << ", read where pydicom has no decoder (shape and geometry checked) " << c.ReadUnverified << ", crashed 0, failed "
    << c.Failures.size();
  return s.str();
}

/** The command line's contract for one input: exit 0 with JSON, or exit 2 with exactly one
 * "depvr: error:" line (a directory may warn of the files it skipped) and nothing on stdout. */
std::string
ContractBroken(const std::vector<std::string> & args, bool read)
{
  const Result res = RunCommand(args);
  if (read)
    return res.Status == 0 ? "" : "info exits " + std::to_string(res.Status) + ": " + res.Err;
  if (res.Status != 2 || !res.Out.empty())
    return "info exits " + std::to_string(res.Status) + " (expected 2): " + res.Err;
  std::istringstream lines(res.Err);
  std::string line;
  int errors = 0;
  while (std::getline(lines, line))
  {
    if (line.rfind("depvr: error: ", 0) == 0)
      ++errors;
    else if (line.rfind("depvr: warning: ", 0) != 0)
      return "info writes a line that is neither the error nor a warning: " + line;
  }
  return errors == 1 ? "" : "info writes " + std::to_string(errors) + " error lines: " + res.Err;
}

/** One input (a file, or a directory with a series chosen) against its record. */
void
Check(const Json & r, const std::string & path, const std::string & series, Counts & counts)
{
  const std::string name = r.at("path").get<std::string>() + (series.empty() ? "" : " --series " + series) +
                           (path != r["path"].get<std::string>() ? " (as " + path + ")" : "");
  const bool image = r.at("status") == "image";
  const std::string reason = r.value("reason", std::string());
  // pydicom here decodes no JPEG (Pillow, GDCM's and pylibjpeg's plug-ins are not installed):
  // depvr may decode such a file (GDCM), the geometry must agree.
  const bool noDecoder = !image && r.contains("shape") && reason.find("handlers are available") != std::string::npos;
  ReadOptions options;
  options.Series = series;
  VolumeType::Pointer v;
  std::string refusal;
  try
  {
    (void)ReadVolumeHeader(path, options);
    v = ReadVolume(path, options);
  }
  catch (const UserError & e)
  {
    refusal = e.what();
  }
  catch (const std::exception & e)
  {
    counts.Failures.push_back(name + ": not a UserError: " + e.what());
    return;
  }
  std::vector<std::string> args{ "info", path };
  if (!series.empty())
    args.insert(args.end(), { "--series", series });
  const std::string broken = ContractBroken(args, refusal.empty());
  if (!broken.empty())
    counts.Failures.push_back(name + ": " + broken);
  if (refusal.find('\n') != std::string::npos)
    counts.Failures.push_back(name + ": refused in more than one line: " + refusal);
  else if (!refusal.empty() && image && r.value("components", 1) == 1)
    counts.Failures.push_back(name + ": refused (" + refusal + "), but pydicom reads it");
  else if (!refusal.empty())
    ++(image ? counts.RefusedWithReason : counts.RefusedLikeReference);
  else if (!image && !noDecoder)
    counts.Failures.push_back(name + ": read, but pydicom cannot (" + reason + ")");
  else
  {
    const std::vector<std::string> diffs = Differences(r, v, image);
    std::string all;
    for (const auto & d : diffs)
      all += (all.empty() ? "" : "; ") + d;
    if (!diffs.empty())
      counts.Failures.push_back(name + ": " + all);
    else
      ++(image ? counts.Identical : counts.ReadUnverified);
  }
}

void
Report(const std::string & kind, const Counts & c)
{
  std::cout << Summary(kind, c) << std::endl;
  ::testing::Test::RecordProperty("identical", c.Identical);
  ::testing::Test::RecordProperty("refused", c.RefusedWithReason + c.RefusedLikeReference);
  std::string failures;
  for (const auto & f : c.Failures)
    failures += "\n  " + f;
  EXPECT_TRUE(c.Failures.empty()) << Summary(kind, c) << failures;
}
} // namespace

TEST(DicomCorpus, EveryFileReadsAsPydicomOrIsRefusedInOneLine)
{
  const Json corpus = LoadRecords();
  Counts c;
  for (const auto & r : corpus.at("records"))
  {
    if (r.at("kind") != "dicom-single")
      continue;
    const std::string path = r.at("path").get<std::string>();
    Check(r, r.value("gzip", false) ? Decompressed(path) : path, "", c);
  }
  if (c.Identical + c.RefusedWithReason + c.RefusedLikeReference + c.ReadUnverified + c.Failures.size() == 0)
    GTEST_SKIP() << "no DICOM records (python3-pydicom and python3-nibabel are not installed)";
  Report("DICOM files", c);
}

TEST(DicomCorpus, EverySeriesReadsAsPydicomOrIsRefusedInOneLine)
{
  const Json corpus = LoadRecords();
  Counts c;
  for (const auto & r : corpus.at("records"))
  {
    if (r.at("kind") != "dicom-series")
      continue;
    const std::string uid = r.at("series_uid").get<std::string>();
    Check(r, SeriesFolder(r), "", c);                  // the series alone in a folder
    Check(r, r.at("path").get<std::string>(), uid, c); // chosen among the folder's others
  }
  if (c.Identical + c.RefusedWithReason + c.RefusedLikeReference + c.ReadUnverified + c.Failures.size() == 0)
    GTEST_SKIP() << "no DICOM series records (python3-pydicom and python3-nibabel are not installed)";
  Report("DICOM series (each alone in a folder, and chosen with --series)", c);
}

/** The executable itself, as a user runs it, on the files that aborted it (GDCM assertions,
 * SIGABRT, exit 134) and on the folders holding them. */
TEST(DicomCorpus, TheExecutableExitsZeroOrTwoOnFilesThatAbortedGDCM)
{
  const std::string root = "/usr/lib/python3/dist-packages/pydicom/data/test_files";
  if (!depvr::testing::Exists(root))
    GTEST_SKIP() << root << " is missing (python3-pydicom)";
  for (const std::string input : { "rtdose_1frame.dcm", "rtdose_expb_1frame.dcm", "rtdose_rle_1frame.dcm",
                                   "dicomdirtests/DICOMDIR-nooffset", "", "dicomdirtests" })
  {
    const std::string path = root + (input.empty() ? "" : "/" + input);
    std::vector<std::string> args{ DEPVR_EXECUTABLE, "info", path };
    std::vector<char *> argv;
    for (auto & a : args)
      argv.push_back(&a[0]);
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid;
    ASSERT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status)) << path << ": killed by signal " << WTERMSIG(status);
    if (WIFEXITED(status))
    {
      EXPECT_TRUE(WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 2) << path << ": exit " << WEXITSTATUS(status);
    }
  }
}
