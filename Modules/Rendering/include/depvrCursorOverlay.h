#ifndef depvrCursorOverlay_h
#define depvrCursorOverlay_h

#include "depvrCamera.h"
#include "depvrImageTypes.h"
#include <array>

namespace depvr
{
/** \brief How the 3D cursor is drawn over a rendered picture (issue 6, thesis figs. 5.16/5.17).
 * \ingroup depvrRendering
 * \sa DrawCursor */
struct CursorStyle
{
  /** Each line runs from -HalfLengthMm to +HalfLengthMm about the point, in mm (default 10). */
  double HalfLengthMm{ 10.0 };                 // each line runs from -HalfLength to +HalfLength
  /** Linear RGB of the lines (default yellow). */
  std::array<double, 3> Color{ { 1, 1, 0 } };  // linear RGB
  /** The weight with which hidden parts are blended over the picture, 0 to 1 (default 0.5). */
  double HiddenOpacity{ 0.5 };                 // hidden parts: blended with this weight ...
  /** Hidden parts are dashed: on for DashPixels pixels, off for DashPixels (default 4). */
  double DashPixels{ 4.0 };                    // ... and dashed: on for DashPixels, off for DashPixels
};

/** \brief Counts of the picture pixels the cursor drew.
 * \ingroup depvrRendering */
struct CursorPixels
{
  /** Pixels drawn solid (visible parts). */
  unsigned long Visible{ 0 };
  /** Pixels drawn dashed (hidden parts). */
  unsigned long Hidden{ 0 };
};

/** \brief Draws the 3D cursor: three axis-aligned (LPS) lines through `point` (LPS mm), projected by the
 * picture's camera frame. A point q of a line is visible when the ray of its pixel has no
 * termination or terminates behind q (Direction . q < Direction . termination point): there it is
 * drawn solid in Color; elsewhere it is hidden behind the reference wall and drawn dashed, blended
 * with weight HiddenOpacity. A pixel that any visible point reaches is drawn solid. Lines are
 * sampled every half pixel; the picture is linear RGB, `termination` the renderer's output 3.
 * \ingroup depvrRendering */
CursorPixels
DrawCursor(RGBImageType * picture, const CameraFrame & frame, const PointImageType * termination,
           const std::array<double, 3> & point, const CursorStyle & style);

} // namespace depvr

#endif
