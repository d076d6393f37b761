#ifndef depvrSlicePanel_h
#define depvrSlicePanel_h

#include "depvrImageTypes.h"
#include "depvrOrthoSlice.h"
#include "depvrWindowLevelImageFilter.h"
#include "nlohmann/json.hpp"
#include <array>
#include <vector>

namespace depvr
{
/** \brief What the 2D fused ortho viewer shows (depvr slices, render --with-slices).
 * \ingroup depvrAnnotation
 * \sa SlicePanel */
struct SlicePanelOptions
{
  /** The point the three slices go through, LPS in mm (default the origin). */
  std::array<double, 3> Cursor{ { 0, 0, 0 } };   // LPS mm
  /** Radiological convention, the patient's left on the picture's right (default true). */
  bool Radiological{ true };
  /** Pixel size of the slices in mm; 0 (default) takes the reference's finest spacing. */
  double Spacing{ 0.0 };                         // mm per pixel; 0: the reference's finest spacing
  /** Saturation of the fused colours, 0 to 1 (default 1). */
  double Saturation{ 1.0 };
  /** The fusion colour map of the slices and the colour bar (default HSV). */
  FusionColorMapEnums::ColorMap ColorMap{ FusionColorMapEnums::ColorMap::HSV }; // slices and colour bar
  /** \var SlicePanelOptions::DependentWindow
   * The dependent's window LOW,HIGH in its units; empty (default): its P1,P99. */
  /** The reference's window LOW,HIGH in its grey levels; empty (default): its P1,P99. */
  std::vector<double> ReferenceWindow, DependentWindow; // LOW,HIGH in the volumes' units; empty: P1,P99
  /** What reference values outside the window become (default Clamp). */
  WindowLevelEnums::Mode ReferenceMode{ WindowLevelEnums::Mode::Clamp };
  /** What dependent values outside the window become (default Clamp). */
  WindowLevelEnums::Mode DependentMode{ WindowLevelEnums::Mode::Clamp };
};

/** \brief Axial, coronal and sagittal fused slices through the cursor side by side, each with the lines
 * of the other two slices (broken around the cursor), L/R/A/P/S/I at its edges and its name, and
 * a colour bar of the dependent window drawn with the same map. `info` receives the effective
 * windows and geometries (and "fusion" when the map is not HSV). `transform` maps reference LPS mm to
 * dependent LPS mm (the registration's result).
 * \ingroup depvrAnnotation
 * \sa SlicePanelOptions, SideBySide, OrthoSlice */
PictureType::Pointer
SlicePanel(const VolumeType * reference, const VolumeType * dependent,
           const itk::MatrixOffsetTransformBase<double, 3, 3> * transform, const SlicePanelOptions & options,
           nlohmann::json & info);

/** \brief Two pictures side by side (tops aligned, a gap of `gap` pixels between, black elsewhere).
 * \ingroup depvrAnnotation */
PictureType::Pointer
SideBySide(const PictureType * left, const PictureType * right, unsigned int gap = 8);

} // namespace depvr

#endif
