#include "depvrVTKImageConversion.h"

#include "itkImageDuplicator.h"
#include "itkVTKImageExport.h"
#include "itkVTKImageImport.h"
#include "vtkImageCast.h"
#include "vtkImageExport.h"
#include "vtkImageImport.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include <cstring>
#include <stdexcept>

namespace depvr
{
namespace
{
// ITK's documented way of joining the two pipelines (ITK's Examples/IO/itkVTKImageIO and the
// ITKVTK module's tests): the importer asks the exporter for everything through callbacks.
template <typename TExporter, typename TImporter>
void
Connect(TExporter * exporter, TImporter * importer)
{
  importer->SetUpdateInformationCallback(exporter->GetUpdateInformationCallback());
  importer->SetPipelineModifiedCallback(exporter->GetPipelineModifiedCallback());
  importer->SetWholeExtentCallback(exporter->GetWholeExtentCallback());
  importer->SetSpacingCallback(exporter->GetSpacingCallback());
  importer->SetOriginCallback(exporter->GetOriginCallback());
  importer->SetDirectionCallback(exporter->GetDirectionCallback());
  importer->SetScalarTypeCallback(exporter->GetScalarTypeCallback());
  importer->SetNumberOfComponentsCallback(exporter->GetNumberOfComponentsCallback());
  importer->SetPropagateUpdateExtentCallback(exporter->GetPropagateUpdateExtentCallback());
  importer->SetUpdateDataCallback(exporter->GetUpdateDataCallback());
  importer->SetDataExtentCallback(exporter->GetDataExtentCallback());
  importer->SetBufferPointerCallback(exporter->GetBufferPointerCallback());
  importer->SetCallbackUserData(exporter->GetCallbackUserData());
}

/** A 2D ITK image of N components of T as vtkImageData, rows flipped (VTK's row 0 is the bottom). */
template <typename TImage, typename TComponent, int VComponents>
vtkSmartPointer<vtkImageData>
FlippedToVTK(const TImage * image, int vtkType)
{
  const auto region = image->GetBufferedRegion();
  const int w = static_cast<int>(region.GetSize(0));
  const int h = static_cast<int>(region.GetSize(1));
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetExtent(0, w - 1, 0, h - 1, 0, 0);
  out->SetSpacing(image->GetSpacing()[0], image->GetSpacing()[1], 1.0);
  out->SetOrigin(0.0, 0.0, 0.0);
  out->AllocateScalars(vtkType, VComponents);
  static_assert(sizeof(typename TImage::PixelType) == VComponents * sizeof(TComponent), "packed pixels");
  const auto * src = reinterpret_cast<const TComponent *>(image->GetBufferPointer());
  auto * dst = static_cast<TComponent *>(out->GetScalarPointer());
  const size_t row = static_cast<size_t>(w) * VComponents;
  for (int j = 0; j < h; ++j)
  {
    std::memcpy(dst + static_cast<size_t>(h - 1 - j) * row, src + static_cast<size_t>(j) * row,
                row * sizeof(TComponent));
  }
  return out;
}
} // namespace

vtkSmartPointer<vtkImageData>
VolumeToVTK(const VolumeType * volume)
{
  if (!volume)
  {
    throw std::invalid_argument("VolumeToVTK: no volume");
  }
  using ExporterType = itk::VTKImageExport<VolumeType>;
  auto exporter = ExporterType::New();
  exporter->SetInput(volume);
  vtkNew<vtkImageImport> importer;
  Connect(exporter.GetPointer(), importer.GetPointer());
  importer->Update();
  // The importer's output points into the ITK buffer; one copy makes it the caller's.
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(importer->GetOutput());
  return out;
}

VolumeType::Pointer
VolumeFromVTK(vtkImageData * image)
{
  if (!image || image->GetNumberOfPoints() == 0 || !image->GetPointData()->GetScalars())
  {
    throw std::invalid_argument("VolumeFromVTK: an empty image (no points or no scalars)");
  }
  if (image->GetNumberOfScalarComponents() != 1)
  {
    throw std::invalid_argument("VolumeFromVTK: the image has " +
                                std::to_string(image->GetNumberOfScalarComponents()) +
                                " components, a volume has one");
  }
  vtkSmartPointer<vtkImageData> input = image;
  if (image->GetScalarType() != VTK_FLOAT)
  {
    vtkNew<vtkImageCast> cast;
    cast->SetInputData(image);
    cast->SetOutputScalarTypeToFloat();
    cast->Update();
    input = cast->GetOutput();
  }
  vtkNew<vtkImageExport> exporter;
  exporter->SetInputData(input);
  using ImporterType = itk::VTKImageImport<VolumeType>;
  auto importer = ImporterType::New();
  Connect(exporter.GetPointer(), importer.GetPointer());
  importer->Update();
  // The importer's output wraps VTK's buffer without owning it: duplicate it (one copy).
  using DuplicatorType = itk::ImageDuplicator<VolumeType>;
  auto duplicator = DuplicatorType::New();
  duplicator->SetInputImage(importer->GetOutput());
  duplicator->Update();
  VolumeType::Pointer volume = duplicator->GetOutput();
  // depvr's volumes start at index 0 (as every reader's): an extent that starts elsewhere moves
  // the origin to its first voxel instead (rounded once; the geometry is otherwise exact).
  const VolumeType::IndexType start = volume->GetLargestPossibleRegion().GetIndex();
  if (start != VolumeType::IndexType{ { 0, 0, 0 } })
  {
    VolumeType::PointType first;
    volume->TransformIndexToPhysicalPoint(start, first);
    volume->SetOrigin(first);
    VolumeType::RegionType region(volume->GetLargestPossibleRegion().GetSize());
    volume->SetRegions(region);
  }
  return volume;
}

vtkSmartPointer<vtkImageData>
PictureToVTK(const PictureType * picture)
{
  return FlippedToVTK<PictureType, unsigned char, 3>(picture, VTK_UNSIGNED_CHAR);
}

vtkSmartPointer<vtkImageData>
RGBAToVTK(const RGBAImageType * image)
{
  return FlippedToVTK<RGBAImageType, float, 4>(image, VTK_FLOAT);
}

vtkSmartPointer<vtkImageData>
MapToVTK(const FloatImageType * image)
{
  return FlippedToVTK<FloatImageType, float, 1>(image, VTK_FLOAT);
}

} // namespace depvr
