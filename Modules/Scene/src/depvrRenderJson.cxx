// depvr render and pick: the JSON of the sidecars and of a picked ray (depvrRenderScene.h).
#include "depvrRenderScene.h"

#include "itkLinearInterpolateImageFunction.h"
#include "itkMetaDataObject.h"
#include <cmath>

namespace depvr
{
using Json = nlohmann::json;
namespace
{
/** A volume at a world point: the nearest voxel's index and value and the trilinear value. */
Json
VolumeAtJson(const VolumeType * image, const itk::Point<double, 3> & point)
{
  Json j;
  VolumeType::IndexType index;
  const bool inside = image->TransformPhysicalPointToIndex(point, index);
  j["inside"] = inside;
  j["point_lps_mm"] = { point[0], point[1], point[2] };
  if (!inside)
  {
    j["index"] = nullptr;
    j["voxel_value"] = nullptr;
    j["value"] = nullptr;
    return j;
  }
  j["index"] = { index[0], index[1], index[2] };
  j["voxel_value"] = image->GetPixel(index);
  auto interpolator = itk::LinearInterpolateImageFunction<VolumeType, double>::New();
  interpolator->SetInputImage(image);
  const double value = interpolator->IsInsideBuffer(point) ? interpolator->Evaluate(point) : image->GetPixel(index);
  j["value"] = std::isfinite(value) ? Json(value) : Json(nullptr);
  return j;
}
} // namespace

Json
GeometryJson(const VolumeType * image, const std::string & path)
{
  Json j;
  j["path"] = path;
  const auto size = image->GetLargestPossibleRegion().GetSize();
  j["size"] = { size[0], size[1], size[2] };
  j["spacing"] = { image->GetSpacing()[0], image->GetSpacing()[1], image->GetSpacing()[2] };
  j["origin"] = { image->GetOrigin()[0], image->GetOrigin()[1], image->GetOrigin()[2] };
  Json d = Json::array();
  for (int r = 0; r < 3; ++r)
  {
    d.push_back({ image->GetDirection()(r, 0), image->GetDirection()(r, 1), image->GetDirection()(r, 2) });
  }
  j["direction"] = d;
  // DICOM (the reader's key, as ITK's GDCMImageIO names it): MONOCHROME1 asks for low values
  // displayed bright; depvr keeps the values as stored and says so here.
  std::string photometric;
  if (itk::ExposeMetaData<std::string>(image->GetMetaDataDictionary(), "0028|0004", photometric))
    j["photometric"] = photometric;
  return j;
}

std::string
SidecarPath(const std::string & picture)
{
  const auto slash = picture.find_last_of('/');
  const auto dot = picture.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return picture + ".json";
  }
  return picture.substr(0, dot) + ".json";
}

Json
PickJson(const DependentRenderingImageFilter::PickResult & r, unsigned int u, unsigned int v,
         const VolumeType * reference, const VolumeType * dependent, const AffineTransformType * transform)
{
  Json j;
  j["pixel"] = { u, v };
  j["hit"] = r.Hit;
  j["terminated"] = r.Terminated;
  if (r.Terminated)
  {
    itk::Point<double, 3> p;
    for (int i = 0; i < 3; ++i)
      p[i] = r.TerminationPoint[i];
    j["termination_point_lps_mm"] = { p[0], p[1], p[2] };
    j["termination_depth_mm"] = r.DepthMm;
    j["reference"] = VolumeAtJson(reference, p);
    if (dependent)
      j["dependent"] = VolumeAtJson(dependent, transform ? transform->TransformPoint(p) : p);
  }
  else
  {
    j["termination_point_lps_mm"] = nullptr;
    j["termination_depth_mm"] = nullptr;
  }
  if (dependent)
  {
    Json visible;
    visible["samples"] = r.DependentCount;
    visible["maximum"] = r.DependentCount > 0 ? Json(r.DependentMaximum) : Json(nullptr);
    visible["mean"] = r.DependentCount > 0 ? Json(r.DependentMean) : Json(nullptr);
    j["visible_dependent"] = visible;
  }
  return j;
}


} // namespace depvr
