// Bad input for every entry point in this tree (render, info, phantom, scene JSON), issue 5:
// each case exits 2 with exactly one line 'depvr: error: <what>: <why>', leaves no file in the
// output directory, and leaves every input byte-identical with its modification time.
#include "depvrCommandLineTesting.h"
#include "depvrCommands.h"
#include "depvrVolumeIO.h"
#include "gtest/gtest.h"
#include <algorithm>
#include <cstring>
#include <map>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

using namespace depvr;

namespace
{
std::string
TempDir()
{
  char pattern[] = "/tmp/depvrBadXXXXXX";
  return ::mkdtemp(pattern);
}

std::string
ReadAll(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void
WriteAll(const std::string & path, const std::string & bytes)
{
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::vector<std::string>
ListDir(const std::string & dir)
{
  std::vector<std::string> names;
  DIR * d = ::opendir(dir.c_str());
  while (dirent * e = ::readdir(d))
  {
    const std::string n = e->d_name;
    if (n != "." && n != "..")
      names.push_back(n);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

/** A NIfTI-1 single-file header (348 bytes + 4 of extension flag) with float32 data. */
std::string
NiftiHeader(const std::vector<int16_t> & dims, const std::vector<float> & pixdim, int16_t sformCode = 0,
            const std::array<float, 12> & sform = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 })
{
  std::string h(352, '\0');
  auto put32 = [&](int at, int32_t v) { std::memcpy(&h[at], &v, 4); };
  auto put16 = [&](int at, int16_t v) { std::memcpy(&h[at], &v, 2); };
  auto putf = [&](int at, float v) { std::memcpy(&h[at], &v, 4); };
  put32(0, 348);
  for (std::size_t i = 0; i < 8; ++i)
    put16(40 + 2 * static_cast<int>(i), i < dims.size() ? dims[i] : 1);
  put16(70, 16);  // datatype float32
  put16(72, 32);  // bitpix
  putf(76, 1.0f); // pixdim[0] = qfac
  for (std::size_t i = 0; i < pixdim.size(); ++i)
    putf(80 + 4 * static_cast<int>(i), pixdim[i]);
  putf(108, 352.0f); // vox_offset
  putf(112, 1.0f);   // scl_slope
  put16(252, 0);     // qform_code
  put16(254, sformCode);
  for (int i = 0; i < 12; ++i)
    putf(280 + 4 * i, sform[i]);
  std::memcpy(&h[344], "n+1\0", 4);
  return h;
}

std::string
FloatData(std::size_t n)
{
  return std::string(n * sizeof(float), '\0');
}

std::string
Gzip(const std::string & bytes)
{
  uLongf size = compressBound(bytes.size()) + 64;
  std::string out(size, '\0');
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  z.next_in = reinterpret_cast<Bytef *>(const_cast<char *>(bytes.data()));
  z.avail_in = static_cast<uInt>(bytes.size());
  z.next_out = reinterpret_cast<Bytef *>(&out[0]);
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

std::string
Nrrd(const std::string & fields, std::size_t dataBytes)
{
  return "NRRD0004\ntype: float\ndimension: 3\nendian: little\nencoding: raw\n" + fields + "\n" +
         std::string(dataBytes, '\0');
}

using depvr::testing::Result;
using depvr::testing::RunCommand;

class BadInput : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    s_In = TempDir();
    const Result r = RunCommand({ "phantom", "pots", "--output-dir", s_In, "--size", "16", "--tolerance", "1e-2" });
    ASSERT_EQ(r.Status, 0) << r.Err;
    const std::string good = ReadAll(s_In + "/reference.nii.gz");
    const std::string raw = NiftiHeader({ 3, 4, 4, 4 }, { 1, 1, 1 }) + FloatData(64);
    // Files: name -> bytes.
    s_Files = {
      { "empty.nii.gz", "" },
      { "truncated.nii.gz", good.substr(0, good.size() / 2) },
      { "cut-header.nii.gz", good.substr(0, 20) },
      { "garbage.nii.gz", std::string(4096, '\x5a') },
      { "garbage.nii", std::string(1000, '\x01') },
      { "garbage.nrrd", "NRRD0004\n\x01\x02\xff garbage\n" },
      { "garbage.mha", "ObjectType = Image\nNDims = banana\n" },
      { "text.txt", "this is not an image\n" },
      { "scene-as-image.json", "{\"size\": \"8x8\"}" },
      { "nifti-negative-dim.nii", NiftiHeader({ 3, -4, 4, 4 }, { 1, 1, 1 }) + FloatData(64) },
      { "nifti-zero-dim.nii", NiftiHeader({ 3, 0, 4, 4 }, { 1, 1, 1 }) + FloatData(64) },
      { "nifti-absurd-dim.nii", NiftiHeader({ 3, 32767, 32767, 32767 }, { 1, 1, 1 }) + FloatData(64) },
      { "nifti-above-memory-limit.nii", NiftiHeader({ 3, 32767, 32767, 3 }, { 1, 1, 1 }) + FloatData(64) },
      { "nifti-bad-ndim.nii", NiftiHeader({ 9, 4, 4, 4 }, { 1, 1, 1 }) + FloatData(64) },
      { "nifti-short-data.nii", NiftiHeader({ 3, 4, 4, 4 }, { 1, 1, 1 }) + FloatData(10) },
      { "nifti-short-data.nii.gz", Gzip(NiftiHeader({ 3, 40, 40, 40 }, { 1, 1, 1 }) + FloatData(100)) },
      { "nifti-zero-spacing.nii", NiftiHeader({ 3, 4, 4, 4 }, { 1, 0, 1 }) + FloatData(64) },
      { "nifti-nan-spacing.nii", NiftiHeader({ 3, 4, 4, 4 }, { 1, std::nanf(""), 1 }) + FloatData(64) },
      { "nifti-singular-sform.nii",
        NiftiHeader({ 3, 4, 4, 4 }, { 1, 1, 1 }, 1, { 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0 }) + FloatData(64) },
      { "nrrd-negative-size.nrrd", Nrrd("sizes: -4 4 4", 256) },
      { "nrrd-zero-size.nrrd", Nrrd("sizes: 0 4 4", 256) },
      { "nrrd-absurd-size.nrrd", Nrrd("sizes: 100000000 100000000 100000000", 256) },
      { "nrrd-above-memory-limit.nrrd", Nrrd("sizes: 2000 2000 1000", 256) },
      { "nrrd-short-data.nrrd", Nrrd("sizes: 4 4 4", 100) },
      { "nrrd-zero-spacing.nrrd", Nrrd("sizes: 4 4 4\nspacings: 1 0 1", 256) },
      { "nrrd-nan-spacing.nrrd", Nrrd("sizes: 4 4 4\nspacings: nan 1 1", 256) },
      { "nrrd-singular-directions.nrrd",
        Nrrd("sizes: 4 4 4\nspace: left-posterior-superior\nspace directions: (1,0,0) (2,0,0) (0,0,1)", 256) },
      { "mha-short-data.mha",
        "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n" +
          std::string(100, '\0') },
      { "mha-zero-spacing.mha", "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementSpacing = 0 1 1\n"
                                "ElementType = MET_FLOAT\nElementDataFile = LOCAL\n" +
                                  std::string(256, '\0') },
      { "mha-missing-data-file.mha",
        "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_FLOAT\nElementDataFile = nowhere.raw\n" },
      // depvrFuzzReadVolume regression: an unknown ElementType made ITK throw outside our checks.
      { "mha-unknown-type.mha", "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_FLmSize\n"
                                "ElementDataFile = LOCAL\n" + std::string(256, '\0') },
      { "vector.nii", NiftiHeader({ 5, 4, 4, 4, 1, 3 }, { 1, 1, 1 }) + FloatData(192) },
      // VNL aborted the process (exit 134, no message) on these orientations.
      { "nifti-nan-sform.nii",
        NiftiHeader({ 3, 4, 4, 4 }, { 1, 1, 1 }, 1, { 1, 0, 0, std::nanf(""), 0, 1, 0, 0, 0, 0, 1, 0 }) + FloatData(64) },
      { "nifti-inf-sform.nii",
        NiftiHeader({ 3, 4, 4, 4 }, { 1, 1, 1 }, 1, { 1, 0, 0, 0, 0, HUGE_VALF, 0, 0, 0, 0, 1, 0 }) + FloatData(64) },
      // HeaderSize skips bytes of the data file: 100000 of a 256-byte file read as zeros.
      { "mhd-header-beyond-data.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_FLOAT\n"
                                      "HeaderSize = 100000\nElementDataFile = mhd-header-beyond-data.raw\n" },
      { "mhd-header-beyond-data.raw", std::string(256, '\0') },
    };
    (void)raw;
    {
      // depvrFuzzReadVolume regression: a vox_offset above 2^64 (the length check's message
      // cast it to an integer: undefined behaviour).
      std::string h = NiftiHeader({ 3, 4, 4, 4 }, { 1, 1, 1 }) + FloatData(64);
      const float huge = 1e30f;
      std::memcpy(&h[108], &huge, 4);
      s_Files.emplace_back("nifti-huge-vox-offset.nii", h);
    }
    for (const auto & f : s_Files)
      WriteAll(s_In + "/" + f.first, f.second);
    ::mkdir((s_In + "/a-directory.nii.gz").c_str(), 0755);
    WriteAll(s_In + "/garbage.tfm", "#Insight Transform File V1.0\nTransform: Nonsense\nParameters: a b\n");
    WriteAll(s_In + "/singular.tfm", "#Insight Transform File V1.0\n#Transform 0\nTransform: AffineTransform_double_3_3\n"
                                     "Parameters: 0 0 0 0 0 0 0 0 0 0 0 0\nFixedParameters: 0 0 0\n");
    WriteAll(s_In + "/empty.tfm", "");
    WriteAll(s_In + "/two.tfm",
             "#Insight Transform File V1.0\n#Transform 0\nTransform: AffineTransform_double_3_3\n"
             "Parameters: 1 0 0 0 1 0 0 0 1 0 0 0\nFixedParameters: 0 0 0\n#Transform 1\n"
             "Transform: AffineTransform_double_3_3\nParameters: 1 0 0 0 1 0 0 0 1 0 0 0\nFixedParameters: 0 0 0\n");
    for (const auto & s : std::vector<std::pair<std::string, std::string>>{
           { "truncated.json", "{\"size\": \"8x" },
           { "array.json", "[1, 2]" },
           { "unknown-key.json", "{\"no-such-option\": 1}" },
           { "nested.json", "{\"size\": [8, {\"a\": 1}]}" },
           { "null.json", "{\"step\": null}" },
           { "flag-as-string.json", "{\"progress\": \"yes\"}" },
           { "bad-value.json", "{\"step\": -1}" },
           { "empty.json", "" },
           { "binary.json", std::string("\xff\xfe\x00\x01", 4) },
           { "deep.json", std::string(100000, '[') },
         })
    {
      WriteAll(s_In + "/" + s.first, s.second);
    }
  }

  void
  SetUp() override
  {
    m_Out = TempDir();
    for (const std::string & name : ListDir(s_In))
    {
      struct stat st;
      ::stat((s_In + "/" + name).c_str(), &st);
      m_Before[name] = { ReadAll(s_In + "/" + name), st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec };
    }
  }

  void
  TearDown() override
  {
    // No input modified, none added or removed.
    EXPECT_EQ(ListDir(s_In).size(), m_Before.size());
    for (const auto & b : m_Before)
    {
      struct stat st;
      ::stat((s_In + "/" + b.first).c_str(), &st);
      EXPECT_EQ(ReadAll(s_In + "/" + b.first), b.second.first) << b.first << " was modified";
      EXPECT_EQ(st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec, b.second.second) << b.first << " was touched";
    }
  }

  /** Exit 2, one line 'depvr: error: <what>: <why>', no file written. */
  void
  ExpectRefused(const std::vector<std::string> & args)
  {
    std::string joined;
    for (const auto & a : args)
      joined += a + " ";
    const Result r = RunCommand(args);
    EXPECT_EQ(r.Status, kExitUsage) << joined << "\n" << r.Err;
    EXPECT_EQ(r.Err.rfind("depvr: error: ", 0), 0u) << joined << "\n" << r.Err;
    EXPECT_EQ(std::count(r.Err.begin(), r.Err.end(), '\n'), 1) << joined << "\n" << r.Err;
    const auto what = r.Err.find(": ", 14);
    EXPECT_NE(what, std::string::npos) << joined << ": no '<what>: <why>' in " << r.Err;
    EXPECT_TRUE(ListDir(m_Out).empty()) << joined << " left a file";
    for (const auto & f : ListDir(m_Out))
      ::unlink((m_Out + "/" + f).c_str());
  }

  std::vector<std::string>
  Render(const std::string & reference, std::initializer_list<std::string> extra = {}) const
  {
    std::vector<std::string> a{ "render", "--reference", reference, "--dependent", s_In + "/dependent.nii.gz",
                                "-o", m_Out + "/out.png", "--size", "8x8" };
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  std::vector<std::string>
  Good(std::initializer_list<std::string> extra) const
  {
    return Render(s_In + "/reference.nii.gz", extra);
  }

  static std::string s_In;
  static std::vector<std::pair<std::string, std::string>> s_Files;
  std::string m_Out;
  std::map<std::string, std::pair<std::string, long long>> m_Before;
};
std::string BadInput::s_In;
std::vector<std::pair<std::string, std::string>> BadInput::s_Files;
} // namespace

TEST_F(BadInput, TheGoodInputsRender)
{
  const Result r = RunCommand(Good({ "--output-depth", m_Out + "/d.nrrd" }));
  EXPECT_EQ(r.Status, 0) << r.Err;
  EXPECT_EQ(ListDir(m_Out).size(), 3u); // out.png, out.json, d.nrrd
}

TEST_F(BadInput, BrokenImageFilesAreRefusedByRenderAndInfo)
{
  std::vector<std::string> names{ "missing.nii.gz", "a-directory.nii.gz" };
  for (const auto & f : s_Files)
    names.push_back(f.first);
  for (const auto & name : names)
  {
    SCOPED_TRACE(name);
    ExpectRefused(Render(s_In + "/" + name));
    ExpectRefused({ "render", "--reference", s_In + "/reference.nii.gz", "--dependent", s_In + "/" + name, "-o",
                    m_Out + "/out.png", "--size", "8x8" });
    ExpectRefused({ "info", s_In + "/" + name });
  }
  ExpectRefused({ "info", "" });
  ExpectRefused(Render(""));
}

TEST_F(BadInput, BrokenTransformsAreRefused)
{
  for (const std::string name : { "garbage.tfm", "singular.tfm", "empty.tfm", "two.tfm", "missing.tfm",
                                  "reference.nii.gz", "a-directory.nii.gz" })
  {
    SCOPED_TRACE(name);
    ExpectRefused(Good({ "--transform", s_In + "/" + name }));
  }
}

TEST_F(BadInput, BrokenScenesAreRefused)
{
  for (const std::string name : { "truncated.json", "array.json", "unknown-key.json", "nested.json", "null.json",
                                  "flag-as-string.json", "bad-value.json", "empty.json", "binary.json", "deep.json",
                                  "missing.json", "a-directory.nii.gz" })
  {
    SCOPED_TRACE(name);
    ExpectRefused(Good({ "--scene", s_In + "/" + name }));
  }
}

TEST_F(BadInput, MalformedOptionValuesAreRefused)
{
  const std::vector<std::vector<std::string>> cases{
    { "--size", "0x8" }, { "--size", "-3x8" }, { "--size", "8" }, { "--size", "8x8x8" }, { "--size", "1e9x1" },
    { "--size", "8.5x8" }, { "--size", "x" }, { "--size", "nanxnan" }, { "--size", "" },
    { "--step", "0" }, { "--step", "-1" }, { "--step", "nan" }, { "--step", "inf" }, { "--step", "abc" },
    { "--step", "1e-300" },
    { "--threshold", "0" }, { "--threshold", "1.5" }, { "--threshold", "-0.1" }, { "--threshold", "nan" },
    { "--tolerance", "0" }, { "--tolerance", "-1" }, { "--tolerance", "nan" }, { "--tolerance", "inf" },
    { "--tolerance", "300" }, { "--tolerance", "abc" },
    { "--zoom", "0" }, { "--zoom", "-2" }, { "--zoom", "inf" },
    { "--azimuth", "nan" }, { "--elevation", "inf" },
    { "--saturation", "2" }, { "--weights", "1" }, { "--weights", "1,-1" }, { "--weights", "1,,2" },
    { "--background", "2,0,0" }, { "--background", "0,0" }, { "--threads", "-1" }, { "--threads", "abc" },
    { "--step", "1e-5" }, { "--step", "1e7" },
    { "--view", "diagonal" }, { "--mode", "x" }, { "--fusion", "x" }, { "--shading", "maybe" },
    { "--depth-limit", "x" },
    { "--ref-opacity", "0:2" }, { "--ref-opacity", "a:b" }, { "--ref-opacity", "," }, { "--ref-opacity", "0:0.5:1" },
    { "--ref-opacity", "nan:0.5" }, { "--ref-color", "0:1:1" }, { "--ref-color", "0:2:0:0" },
    { "--dep-opacity", "1e400:0.5" }, { "--dep-color", "::::" }, { "--dep-sigmoid", "1" },
    { "--dep-sigmoid", "nan,1" }, { "--dep-sigmoid-max", "2" }, { "--ref-materials", "1:0:0.5:1:1:1" },
    { "--ref-materials", "1:1:1" }, { "--exponent", "-1" }, { "--ambient", "nan" },
    { "--no-such-option", "1" },
    { "-o", "/nonexistent-dir/out.png" }, { "-o", "/tmp" }, { "-o", "out.jpg" }, { "-o", "" },
    { "--output-depth", "/nonexistent-dir/d.nrrd" }, { "--output-depth", "d.png" },
    { "--output-termination", "t.txt" },
  };
  for (const auto & c : cases)
  {
    SCOPED_TRACE(c[0] + " " + c[1]);
    std::vector<std::string> args = Good({});
    args.insert(args.end(), c.begin(), c.end());
    ExpectRefused(args);
  }
  // An output overwriting an input, and a sidecar overwriting an input.
  ExpectRefused(Good({ "--output-depth", s_In + "/reference.nii.gz" }));
}

TEST_F(BadInput, UnwritableOutputsLeaveNothing)
{
  // Root may write anywhere on a normal file system: /proc is writable for nobody.
  ExpectRefused(Good({ "-o", "/proc/depvr-out.png" }));
  ExpectRefused(Good({ "--output-depth", "/proc/depvr-depth.nrrd" }));
  ExpectRefused({ "phantom", "pots", "--output-dir", "/proc", "--size", "8" });
}

TEST_F(BadInput, PhantomOptionsAreChecked)
{
  for (const std::vector<std::string> & extra : std::vector<std::vector<std::string>>{
         { "--size", "0" }, { "--size", "5" }, { "--size", "-8" }, { "--size", "99999" }, { "--size", "abc" },
         { "--tolerance", "0" }, { "--tolerance", "nan" }, { "--tolerance", "-1" }, { "--threads", "-1" } })
  {
    SCOPED_TRACE(extra[0] + " " + extra[1]);
    std::vector<std::string> args{ "phantom", "pots", "--output-dir", m_Out };
    args.insert(args.end(), extra.begin(), extra.end());
    ExpectRefused(args);
  }
  ExpectRefused({ "phantom", "teapot", "--output-dir", m_Out });
  ExpectRefused({ "phantom", "pots", "--output-dir", m_Out + "/missing/parent" });
  ExpectRefused({ "phantom", "pots", "--output-dir", s_In + "/reference.nii.gz" });
  ExpectRefused({ "phantom", "pots" });
  ExpectRefused({ "nonsense" });
}

// Header checks come before any allocation: a file claiming terabytes is refused by
// ReadVolume itself with a memory-limit error.
TEST_F(BadInput, ImagesAboveTheMemoryLimitAreRefusedBeforeAllocation)
{
  try
  {
    ReadVolume(s_In + "/nifti-above-memory-limit.nii");
    FAIL() << "read";
  }
  catch (const UserError & e)
  {
    EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
  }
  try
  {
    ReadVolume(s_In + "/reference.nii.gz", 1024); // 16^3 floats need 16 KiB
    FAIL() << "read";
  }
  catch (const UserError & e)
  {
    EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
  }
}
