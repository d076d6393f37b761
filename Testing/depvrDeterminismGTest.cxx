// Determinism (issue 5): the same inputs and options give byte-identical pictures and float
// maps across runs and across thread counts, through the command line.
#include "depvrCommands.h"
#include "gtest/gtest.h"
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

using namespace depvr;

namespace
{
std::string
ReadAll(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int
RunDepvr(const std::vector<std::string> & args)
{
  ::testing::internal::CaptureStderr();
  const int status = RunMain(args);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, 0) << err;
  return status;
}
} // namespace

TEST(Determinism, PicturesAndMapsAreByteIdenticalAcrossRunsAndThreadCounts)
{
  char pattern[] = "/tmp/depvrDetXXXXXX";
  const std::string dir = ::mkdtemp(pattern);
  ASSERT_EQ(RunDepvr({ "phantom", "pots", "--output-dir", dir, "--size", "24", "--tolerance", "1e-3" }), 0);
  const std::vector<std::string> outputs{ "out.png", "ref.png", "dep.nrrd", "depth.nrrd", "term.mha", "depth.nii.gz" };
  for (const std::string mode : { "fused", "dependent", "independent" })
  {
    for (const std::string limit : { "single-pass", "two-pass" })
    {
      std::map<std::string, std::string> first;
      int run = 0;
      for (const std::string threads : { "1", "2", "3", "2", "1" })
      {
        const std::string o = dir + "/" + std::to_string(run++) + "-";
        ASSERT_EQ(RunDepvr({ "render", "--reference", dir + "/reference.nii.gz", "--dependent", dir + "/dependent.nii.gz",
                        "--size", "37x29", "--elevation", "30", "--azimuth", "20", "--mode", mode, "--depth-limit",
                        limit, "--threads", threads, "-o", o + "out.png", "--output-reference", o + "ref.png",
                        "--output-dependent", o + "dep.nrrd", "--output-depth", o + "depth.nrrd",
                        "--output-termination", o + "term.mha", "--step", "0.7" }),
                  0);
        ASSERT_EQ(RunDepvr({ "render", "--reference", dir + "/reference.nii.gz", "--dependent", dir + "/dependent.nii.gz",
                        "--size", "37x29", "--elevation", "30", "--azimuth", "20", "--mode", mode, "--depth-limit",
                        limit, "--threads", threads, "-o", o + "x.png", "--output-depth", o + "depth.nii.gz",
                        "--step", "0.7" }),
                  0);
        for (const auto & name : outputs)
        {
          const std::string bytes = ReadAll(o + name);
          EXPECT_GT(bytes.size(), 0u) << name;
          if (first.count(name) == 0)
            first[name] = bytes;
          else
            EXPECT_TRUE(bytes == first[name]) << mode << " " << limit << " threads " << threads << ": " << name
                                              << " differs from the first run";
        }
      }
    }
  }
}
