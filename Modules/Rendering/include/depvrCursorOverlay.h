#ifndef depvrCursorOverlay_h
#define depvrCursorOverlay_h

#include "depvrCamera.h"
#include "depvrImageTypes.h"
#include <array>

namespace depvr
{
/** How the 3D cursor is drawn over a rendered picture (issue 6, thesis figs. 5.16/5.17). */
struct CursorStyle
{
  double HalfLengthMm{ 10.0 };                 // each line runs from -HalfLength to +HalfLength
  std::array<double, 3> Color{ { 1, 1, 0 } };  // linear RGB
  double HiddenOpacity{ 0.5 };                 // hidden parts: blended with this weight ...
  double DashPixels{ 4.0 };                    // ... and dashed: on for DashPixels, off for DashPixels
};

/** Counts of the picture pixels the cursor drew. */
struct CursorPixels
{
  unsigned long Visible{ 0 };
  unsigned long Hidden{ 0 };
};

/** Draws the 3D cursor: three axis-aligned (LPS) lines through `point` (LPS mm), projected by the
 * picture's camera frame. A point q of a line is visible when the ray of its pixel has no
 * termination or terminates behind q (Direction . q < Direction . termination point): there it is
 * drawn solid in Color; elsewhere it is hidden behind the reference wall and drawn dashed, blended
 * with weight HiddenOpacity. A pixel that any visible point reaches is drawn solid. Lines are
 * sampled every half pixel; the picture is linear RGB, `termination` the renderer's output 3. */
CursorPixels
DrawCursor(RGBImageType * picture, const CameraFrame & frame, const PointImageType * termination,
           const std::array<double, 3> & point, const CursorStyle & style);

} // namespace depvr

#endif
