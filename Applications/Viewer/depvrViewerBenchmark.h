#ifndef depvrViewerBenchmark_h
#define depvrViewerBenchmark_h

#include "nlohmann/json.hpp"

namespace depvr
{
class ViewerWindow;

/** `depvr view --benchmark`: the 3D view maximised at width x height, then `cycles` scripted drags
 * of `moves` mouse moves (4 pixels each, each waiting for its frame), a rest of `restMs` and a
 * release each. Returns the drag's frames per second, the coarse frames' factor and times, and the
 * time from each release (and from the last move) to the refined (full-quality) picture on screen. */
nlohmann::json
RunViewerBenchmark(ViewerWindow & window, unsigned int width, unsigned int height, int cycles, int moves,
                   int restMs = 0);
} // namespace depvr

#endif
