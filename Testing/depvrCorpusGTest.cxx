// Issue 20: depvr reads the files other programs wrote as nibabel and pydicom do. The records come
// from Testing/corpus/depvr_corpus_expected.py (ctest fixture "corpus"), never from depvr's reader;
// the harness is depvrCorpusTesting.h. One case per kind of file; each lists every failing file.
#include "depvrCorpusTesting.h"
#include "gtest/gtest.h"
#include <iostream>

using namespace depvr;
using namespace depvr::testing;

TEST(CorpusNifti, EveryNiftiAndAnalyzeFileReadsAsNibabel)
{
  const nlohmann::json corpus = LoadCorpus();
  const auto isNifti = [](const nlohmann::json & r) {
    return r.at("kind").get<std::string>().rfind("dicom", 0) != 0;
  };
  const auto read = [](const nlohmann::json & r, VolumeHeader & h) {
    const std::string path = r.at("path").get<std::string>();
    h = ReadVolumeHeader(path);
    return ReadVolume(path, ReadOptions());
  };
  // The one refusal of a file nibabel reads that the documentation allows: a sheared affine.
  const auto refusalAllowed = [](const nlohmann::json & r) {
    return r.value("sheared", false) ? std::string("sheared affine") : std::string();
  };
  const CorpusCounts c = RunCorpus(corpus, isNifti, read, refusalAllowed);
  if (c.Identical + c.RefusedAsExpected + c.RefusedWithReason + c.Failures.size() == 0)
    GTEST_SKIP() << "no NIfTI/Analyze records (python3-nibabel and mricron-data are not installed)";
  std::cout << Summary("NIfTI/Analyze", c) << std::endl;
  ::testing::Test::RecordProperty("identical", c.Identical);
  ::testing::Test::RecordProperty("refused", c.RefusedAsExpected + c.RefusedWithReason);
  std::string failures;
  for (const auto & f : c.Failures)
    failures += "\n  " + f;
  EXPECT_TRUE(c.Failures.empty()) << Summary("NIfTI/Analyze", c) << failures;
}
