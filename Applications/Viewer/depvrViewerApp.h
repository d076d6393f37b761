#ifndef depvrViewerApp_h
#define depvrViewerApp_h

#include "depvrRenderDescription.h"
#include <string>
#include <vector>

namespace depvr
{
/** The viewer's own options (beside every render option). */
struct ViewerOptions
{
  bool Benchmark{ false };
  std::string BenchmarkSize = "1024x768";
  int BenchmarkCycles{ 5 }, BenchmarkMoves{ 60 };
  int BenchmarkRest{ 0 }; // ms the mouse rests before each release
  std::string BenchmarkJson;
  std::string Grab; // save the window's picture once it is refined, then quit
};

/** Parses the arguments into a description and the viewer's options; false when --help was
 * printed. Throws UserError or CLI11's errors. */
bool
ParseViewerArguments(const std::vector<std::string> & args, RenderDescription & d, ViewerOptions & options);

/** The whole program: parse, read the pair, then the window (or the benchmark). */
int
RunViewer(int argc, char * argv[]);
} // namespace depvr

#endif
