#ifndef depvrPlot_h
#define depvrPlot_h

#include "depvrImageTypes.h"
#include <array>
#include <string>
#include <vector>

namespace depvr
{
/** A log-log scatter plot rendered into a picture, with no dependency beyond ITK's image: the
 * bench's time-vs-error figure. Series are drawn in order; a series may be joined by a line. */
struct PlotSeries
{
  std::string Label;
  std::array<unsigned char, 3> Color{ { 0, 0, 0 } };
  std::vector<std::array<double, 2>> Points; // (x, y), both > 0
  bool Line = false;
  bool Hollow = false;
};

PictureType::Pointer
LogLogPlot(const std::vector<PlotSeries> & series, const std::string & xLabel, const std::string & yLabel,
           unsigned int width = 800, unsigned int height = 560);

/** Indices of the points no other point beats in both coordinates (smaller is better). */
std::vector<std::size_t>
ParetoFront(const std::vector<std::array<double, 2>> & points);

} // namespace depvr

#endif
