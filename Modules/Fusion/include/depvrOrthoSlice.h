#ifndef depvrOrthoSlice_h
#define depvrOrthoSlice_h

#include "depvrFusionColorMap.h"
#include "depvrImageTypes.h"
#include "itkMatrixOffsetTransformBase.h"
#include <array>
#include <string>

namespace depvr
{
/** \brief The three orthogonal slices of the 2D fused viewer (issue 6, thesis 5.2).
 * \ingroup depvrFusion */
enum class SliceOrientation : uint8_t
{
  /** Normal z (LPS): anterior at the top. */
  Axial,    // normal z (LPS): anterior at the top
  /** Normal y: superior at the top. */
  Coronal,  // normal y: superior at the top
  /** Normal x: superior at the top, anterior on the left. */
  Sagittal  // normal x: superior at the top, anterior on the left
};
/** \brief "axial", "coronal" or "sagittal".
 * \ingroup depvrFusion */
std::string
ToString(SliceOrientation orientation);

/** \brief Pixel grid of one slice through a cursor, in LPS mm. Pixel centres lie at
 * cursor + (column - CursorColumn) * Spacing * HorizontalSign along HorizontalAxis and
 * cursor + (row - CursorRow) * Spacing * VerticalSign along VerticalAxis (rows top to bottom),
 * so the cursor is a pixel centre; the grid covers the given box. Radiological display puts the
 * patient's right (-x) on the screen's left in axial and coronal slices (the patient seen from
 * the feet or the front), neurological display puts it on the right; sagittal slices show
 * anterior on the left in both.
 * \ingroup depvrFusion
 * \sa MakeSliceGeometry */
struct SliceGeometry
{
  /** Which slice (default Axial). */
  SliceOrientation Orientation{ SliceOrientation::Axial };
  /** \var SliceGeometry::VerticalAxis
   * The LPS axis (0 x, 1 y, 2 z) along the picture's rows, top to bottom (default 1). */
  /** \var SliceGeometry::NormalAxis
   * The LPS axis normal to the slice (default 2). */
  /** The LPS axis (0 x, 1 y, 2 z) along the picture's columns, left to right (default 0). */
  int HorizontalAxis{ 0 }, VerticalAxis{ 1 }, NormalAxis{ 2 };
  /** \var SliceGeometry::VerticalSign
   * +1 or -1: whether rows run along VerticalAxis or against it (default 1). */
  /** +1 or -1: whether columns run along HorizontalAxis or against it (default 1). */
  double HorizontalSign{ 1.0 }, VerticalSign{ 1.0 };
  /** The point the slice goes through, a pixel centre, LPS in mm. */
  std::array<double, 3> Cursor{ { 0, 0, 0 } };
  /** Pixel size in mm (default 1). */
  double Spacing{ 1.0 };
  /** \var SliceGeometry::Height
   * Picture height in pixels (default 1). */
  /** Picture width in pixels (default 1). */
  unsigned int Width{ 1 }, Height{ 1 };
  /** \var SliceGeometry::CursorRow
   * The row of the cursor's pixel. */
  /** The column of the cursor's pixel. */
  long CursorColumn{ 0 }, CursorRow{ 0 };

  /** The centre of pixel (column, row), LPS in mm. */
  std::array<double, 3>
  Point(long column, long row) const
  {
    std::array<double, 3> p = Cursor;
    p[HorizontalAxis] += HorizontalSign * Spacing * static_cast<double>(column - CursorColumn);
    p[VerticalAxis] += VerticalSign * Spacing * static_cast<double>(row - CursorRow);
    return p;
  }
  /** Screen labels of the picture's left, right, top and bottom edges (L, R, A, P, S, I). */
  std::array<char, 4>
  EdgeLabels() const;
};

/** \brief The slice grid over box {X0, X1, Y0, Y1, Z0, Z1} (LPS mm) through cursor (LPS mm), pixel spacing in mm;
 * radiological or neurological display (SliceGeometry).
 * \ingroup depvrFusion */
SliceGeometry
MakeSliceGeometry(SliceOrientation orientation, const std::array<double, 6> & box, const std::array<double, 3> & cursor,
                  double spacing, bool radiological);

/** \brief Axis-aligned LPS box around a volume's domain (the box of its first and last voxel centres), in mm.
 * \ingroup depvrFusion */
std::array<double, 6>
DomainBox(const VolumeType * image);

/** \brief A volume's value at a world point (LPS mm) by trilinear interpolation, NaN outside its domain.
 * \ingroup depvrFusion */
double
SampleVolume(const VolumeType * image, const std::array<double, 3> & point);

/** \brief One fused slice: at each pixel, FusionColor(map, V, g, defined, saturation) with V the
 * reference value (already window/levelled onto [0,1]; 0 outside its domain), g the dependent value
 * at transform(point) (window/levelled onto [0,1]), defined where that point is inside the
 * dependent's domain and g > 0 (above the window's low bound). The same colour function as the 3D
 * HSVFusionImageFilter (PerceptualFusionImageFilter for the perceptual map), so equal inputs give
 * equal colours. Output: the map's values (linear RGB for HSV, sRGB-encoded for perceptual). `transform` maps reference LPS mm to dependent LPS mm.
 * \ingroup depvrFusion
 * \sa MakeSliceGeometry, HSVFusionColor, PerceptualFusionColor */
RGBImageType::Pointer
FusedSlice(const VolumeType * reference, const VolumeType * dependent,
           const itk::MatrixOffsetTransformBase<double, 3, 3> * transform, const SliceGeometry & geometry,
           double saturation, FusionColorMapEnums::ColorMap map = FusionColorMapEnums::ColorMap::HSV);

} // namespace depvr

#endif
