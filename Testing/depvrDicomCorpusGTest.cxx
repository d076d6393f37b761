// Issue 20, DICOM: depvr reads the DICOM files and series of Debian's python3-pydicom and
// python3-nibabel test data as pydicom does, or refuses them in one line, and none crashes it. The
// records come from Testing/corpus/depvr_corpus_expected.py (ctest fixture "corpus": pydicom,
// never depvr's reader); the harness is depvrCorpusTesting.h. Each input is read in-process and
// through `depvr info` (RunMain), which must agree: exit 0, or exit 2 with one error line.
#include "depvrCommandLineTesting.h"
#include "depvrCorpusTesting.h"
#include "gtest/gtest.h"
#include <fcntl.h>
#include <iostream>
#include <spawn.h>
#include <sys/wait.h>
#include <zlib.h>

extern char ** environ;

using namespace depvr;
using namespace depvr::testing;
using Json = nlohmann::json;

namespace
{
/** A .gz record decompressed to a temporary file (depvr, like GDCM, reads no gzip). */
std::string
Decompressed(const std::string & path)
{
  const std::string name = path.substr(path.find_last_of('/') + 1);
  const std::string out = TempDir() + "/" + name.substr(0, name.size() - 3);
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

/** What breaks the command line's contract for `depvr info` on the input: "" when it exits 0
 * (read) or 2 with exactly one "depvr: error:" line, nothing on stdout, and only warnings of
 * skipped files besides (refused). */
std::string
InfoContractBroken(const std::string & input, const std::string & series, bool read)
{
  std::vector<std::string> args{ "info", input };
  if (!series.empty())
    args.insert(args.end(), { "--series", series });
  const Result res = RunCommand(args);
  if (read)
    return res.Status == 0
             ? ""
             : "info exits " + std::to_string(res.Status) + " where ReadVolume reads: " + res.Err;
  if (res.Status != 2 || !res.Out.empty())
    return "info exits " + std::to_string(res.Status) + " (2 expected): " + res.Err;
  std::istringstream lines(res.Err);
  std::string line;
  int errors = 0;
  while (std::getline(lines, line))
  {
    if (line.rfind("depvr: error: ", 0) == 0)
      ++errors;
    else if (line.rfind("depvr: warning: ", 0) != 0)
      return "info writes a line that is neither its error nor a warning: " + line;
  }
  return errors == 1 ? "" : "info writes " + std::to_string(errors) + " error lines: " + res.Err;
}

/** ReadVolumeHeader and ReadVolume of the input, and `depvr info` on it, which must agree; a
 * broken contract is thrown as a std::logic_error, which the harness counts as a failure. */
VolumeType::Pointer
ReadBothWays(const std::string & input, const std::string & series, VolumeHeader & h)
{
  ReadOptions options;
  options.Series = series;
  VolumeType::Pointer v;
  try
  {
    h = ReadVolumeHeader(input, options);
    v = ReadVolume(input, options);
  }
  catch (const UserError &)
  {
    const std::string broken = InfoContractBroken(input, series, false);
    if (!broken.empty())
      throw std::logic_error(broken);
    throw;
  }
  const std::string broken = InfoContractBroken(input, series, true);
  if (!broken.empty())
    throw std::logic_error(broken);
  return v;
}

bool
IsKind(const Json & r, const char * kind)
{
  return r.at("kind") == kind;
}

/** pydicom reads colour images (3 samples per pixel); depvr reads scalar volumes only. */
std::string
ColourMayBeRefused(const Json & r)
{
  return r.value("components", 1) != 1 ? "a colour image" : "";
}

/** pydicom here has no JPEG, JPEG 2000 or JPEG-LS decoder (Pillow and its plug-ins are not
 * installed); GDCM decodes them, so depvr may read such a file with the shape and geometry of the
 * record. */
bool
ReferenceLacksTheDecoder(const Json & r)
{
  return r.contains("shape") &&
         r.value("reason", std::string()).find("handlers are available") != std::string::npos;
}

void
Report(const std::string & kind, const CorpusCounts & c)
{
  if (c.Identical + c.RefusedAsExpected + c.RefusedWithReason + c.ReadWithoutValues + c.Failures.size() == 0)
    GTEST_SKIP() << "no " << kind << " records (python3-pydicom and python3-nibabel are not installed)";
  // The process that read them all is still here: none crashed it.
  std::cout << Summary(kind, c) << ", crashed 0" << std::endl;
  ::testing::Test::RecordProperty("identical", c.Identical);
  ::testing::Test::RecordProperty("refused", c.RefusedAsExpected + c.RefusedWithReason);
  std::string failures;
  for (const auto & f : c.Failures)
    failures += "\n  " + f;
  EXPECT_TRUE(c.Failures.empty()) << Summary(kind, c) << failures;
}
} // namespace

TEST(CorpusDicom, EveryFileReadsAsPydicomOrIsRefusedInOneLine)
{
  const Json corpus = LoadCorpus();
  const auto read = [](const Json & r, VolumeHeader & h) {
    const std::string path = r.at("path").get<std::string>();
    return ReadBothWays(r.value("gzip", false) ? Decompressed(path) : path, "", h);
  };
  Report("DICOM files", RunCorpus(
                          corpus, [](const Json & r) { return IsKind(r, "dicom-single"); }, read,
                          ColourMayBeRefused, ReferenceLacksTheDecoder));
}

TEST(CorpusDicom, EverySeriesAloneInAFolderReadsAsPydicomOrIsRefusedInOneLine)
{
  const Json corpus = LoadCorpus();
  const auto read = [](const Json & r, VolumeHeader & h) { return ReadBothWays(SeriesFolder(r), "", h); };
  Report("DICOM series alone in a folder",
         RunCorpus(
           corpus, [](const Json & r) { return IsKind(r, "dicom-series"); }, read, ColourMayBeRefused));
}

TEST(CorpusDicom, EverySeriesChosenWithSeriesAmongOthersReadsAsPydicomOrIsRefusedInOneLine)
{
  const Json corpus = LoadCorpus();
  const auto read = [](const Json & r, VolumeHeader & h) {
    return ReadBothWays(r.at("path").get<std::string>(), r.at("series_uid").get<std::string>(), h);
  };
  Report("DICOM series chosen with --series",
         RunCorpus(
           corpus, [](const Json & r) { return IsKind(r, "dicom-series"); }, read, ColourMayBeRefused));
}

/** The executable itself, as a user runs it, on the files that aborted it (GDCM assertions,
 * SIGABRT, exit 134) and on the folders holding them. */
TEST(CorpusDicom, TheExecutableExitsZeroOrTwoOnFilesThatAbortedGDCM)
{
  const std::string root = "/usr/lib/python3/dist-packages/pydicom/data/test_files";
  if (!Exists(root))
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
      EXPECT_TRUE(WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 2)
        << path << ": exit " << WEXITSTATUS(status);
    }
  }
}
