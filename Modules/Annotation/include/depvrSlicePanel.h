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
/** What the 2D fused ortho viewer shows (depvr slices, render --with-slices). */
struct SlicePanelOptions
{
  std::array<double, 3> Cursor{ { 0, 0, 0 } };   // LPS mm
  bool Radiological{ true };
  double Spacing{ 0.0 };                         // mm per pixel; 0: the reference's finest spacing
  double Saturation{ 1.0 };
  FusionColorMapEnums::ColorMap ColorMap{ FusionColorMapEnums::ColorMap::HSV }; // slices and colour bar
  std::vector<double> ReferenceWindow, DependentWindow; // LOW,HIGH in the volumes' units; empty: P1,P99
  WindowLevelEnums::Mode ReferenceMode{ WindowLevelEnums::Mode::Clamp };
  WindowLevelEnums::Mode DependentMode{ WindowLevelEnums::Mode::Clamp };
};

/** Axial, coronal and sagittal fused slices through the cursor side by side, each with the lines
 * of the other two slices (broken around the cursor), L/R/A/P/S/I at its edges and its name, and
 * a colour bar of the dependent window drawn with the same map. `info` receives the effective
 * windows and geometries (and "fusion" when the map is not HSV). */
PictureType::Pointer
SlicePanel(const VolumeType * reference, const VolumeType * dependent,
           const itk::MatrixOffsetTransformBase<double, 3, 3> * transform, const SlicePanelOptions & options,
           nlohmann::json & info);

/** Two pictures side by side (tops aligned, a gap between, black elsewhere). */
PictureType::Pointer
SideBySide(const PictureType * left, const PictureType * right, unsigned int gap = 8);

} // namespace depvr

#endif
