// libFuzzer target: the option-list parsers (ParseOpacityPoints, ParseColorPoints,
// ParseNumberList) and every render option value through RunMain, which stops at the option
// checks (the output directory does not exist, so nothing is read or written).
#include "depvrCLI.h"
#include "depvrCommands.h"
#include "depvrError.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include <iostream>
#include <stdexcept>

extern "C" int
LLVMFuzzerInitialize(int *, char ***)
{
  std::cerr.rdbuf(nullptr); // RunMain's error lines
  return 0;
}

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t * data, size_t size)
{
  if (size < 1)
    return 0;
  const std::string text(reinterpret_cast<const char *>(data + 1), size - 1);
  static const char * options[] = { "--size",     "--step",        "--threshold",  "--zoom",        "--weights",
                                    "--background", "--ref-opacity", "--ref-color", "--dep-opacity", "--dep-color",
                                    "--dep-sigmoid", "--ref-materials", "--azimuth", "--saturation", "--threads",
                                    "--view",       "--mode" };
  const unsigned selector = data[0];
  try
  {
    switch (selector % 4)
    {
      case 0:
        depvr::ParseOpacityPoints(text);
        break;
      case 1:
        depvr::ParseColorPoints(text);
        break;
      case 2:
        depvr::ParseNumberList(text, 1 + (selector / 4) % 4, "--fuzz");
        break;
      default:
      {
        const char * option = options[(selector / 4) % (sizeof options / sizeof options[0])];
        const int status = depvr::RunMain({ "render", "--reference", "/nonexistent/r.nii", "-o",
                                            "/nonexistent-depvr-fuzz/out.png", option, text });
        if (status != depvr::kExitUsage)
          __builtin_trap(); // every path must end in a user error here
      }
    }
  }
  catch (const std::invalid_argument &)
  {
  }
  catch (const depvr::UserError &)
  {
  }
  return 0;
}
