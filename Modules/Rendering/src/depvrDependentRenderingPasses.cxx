// DependentRenderingImageFilter's frame: the context of the frame (views, tables, grids,
// footprints), the passes over the picture that trace its rays, and Pick. The filter's
// parameters, outputs and pipeline information are in depvrDependentRenderingImageFilter.cxx.
#include "depvrDependentRenderingImageFilter.h"

#include "depvrRayTraversals.h"
#include "depvrVolumeStatistics.h"
#include "itkMultiThreaderBase.h"
#include <chrono>
#include <limits>

namespace depvr
{
namespace
{
using namespace detail;

void
FillMatrix(VolumeView & view, const VolumeType * image, const itk::Matrix<double, 3, 3> & linear,
           const itk::Vector<double, 3> & offset)
{
  // idx = S^-1 D^-1 (linear * p + offset - origin)
  const auto & direction = image->GetDirection();
  const auto inverse = direction.GetInverse();
  const auto spacing = image->GetSpacing();
  const auto origin = image->GetOrigin();
  double sd[3][3];
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      sd[i][j] = inverse(i, j) / spacing[i];
    }
  }
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      double m = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        m += sd[i][k] * linear(k, j);
      }
      view.M[i][j] = m;
    }
    double o = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      o += sd[i][k] * (offset[k] - origin[k]);
    }
    view.O[i] = o;
  }
}

VolumeView
MakeView(const VolumeType * image)
{
  VolumeView view;
  const auto size = image->GetBufferedRegion().GetSize();
  view.Data = image->GetBufferPointer();
  for (int a = 0; a < 3; ++a)
  {
    view.Size[a] = static_cast<long>(size[a]);
  }
  view.Stride[0] = 1;
  view.Stride[1] = view.Size[0];
  view.Stride[2] = view.Size[0] * view.Size[1];
  view.Finish();
  itk::Matrix<double, 3, 3> identity;
  identity.SetIdentity();
  FillMatrix(view, image, identity, itk::Vector<double, 3>(0.0));
  return view;
}

/** The context shared by GenerateData and Pick: frame, step, views, tables and cutting. */
void
FillContext(RenderContext & c, const DependentRenderingImageFilter & f, const VolumeType * reference,
            const ClassificationTable * referenceTable, const VolumeType * dependent,
            const ClassificationTable * dependentTable)
{
  const CameraFrame & frame = f.GetCameraFrame();
  c.Frame = frame;
  for (int i = 0; i < 3; ++i)
  {
    c.Direction[i] = frame.Direction[i];
    c.DirectionF[i] = static_cast<float>(frame.Direction[i]);
  }
  c.Step = f.GetStep();
  c.InvStep = 1.0 / c.Step;
  c.Threshold = static_cast<float>(f.GetThreshold());
  c.Reference = MakeView(reference);
  c.ReferenceTable = referenceTable;
  const auto & clip = f.GetClipBox();
  const auto & cut = f.GetCutBox();
  c.HasCut = cut[0] <= cut[1] && cut[2] <= cut[3] && cut[4] <= cut[5];
  bool clipped = false;
  for (int a = 0; a < 6; ++a)
  {
    c.Clip[a] = clip[a];
    c.Cut[a] = cut[a];
    clipped = clipped || std::isfinite(clip[a]);
  }
  c.Cutting = clipped || c.HasCut;
  if (dependent)
  {
    c.Dependent = MakeView(dependent);
    if (f.GetTransform())
    {
      FillMatrix(c.Dependent, dependent, f.GetTransform()->GetMatrix(), f.GetTransform()->GetOffset());
    }
    c.DependentTable = dependentTable;
    // The comparison compositings look at the dependent's values, not only where it is opaque.
    c.HasDependent = dependentTable->IsAnywhereOpaque() ||
                     f.GetDependentCompositing() != DependentRenderingEnums::DependentCompositing::Over;
    // A PET resampled onto the MRI grid: the cell of a sample is the same in both volumes.
    c.SameGrid = true;
    for (int i = 0; i < 3; ++i)
    {
      c.SameGrid = c.SameGrid && c.Dependent.Size[i] == c.Reference.Size[i] && c.Dependent.O[i] == c.Reference.O[i];
      for (int j = 0; j < 3; ++j)
      {
        c.SameGrid = c.SameGrid && c.Dependent.M[i][j] == c.Reference.M[i][j];
      }
    }
  }
  const double zero[3] = { 0.0, 0.0, 0.0 };
  c.ReferenceDirection = ToIndexRay(c.Reference, zero, c.Direction);
  c.DependentDirection = ToIndexRay(c.Dependent, zero, c.Direction);
}

/** The map from the reference's continuous indices to the dependent's, q = A p + b: both views
 * map world points (idx = M p + O), so A = M_d M_r^-1 and b = O_d - A O_r. */
void
ReferenceToDependent(const VolumeView & reference, const VolumeView & dependent, double map[3][4])
{
  const auto & m = reference.M;
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  double inverse[3][3];
  inverse[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det;
  inverse[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
  inverse[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
  inverse[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det;
  inverse[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
  inverse[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
  inverse[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det;
  inverse[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
  inverse[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
  for (int i = 0; i < 3; ++i)
  {
    double offset = dependent.O[i];
    for (int j = 0; j < 3; ++j)
    {
      double a = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        a += dependent.M[i][k] * inverse[k][j];
      }
      map[i][j] = a;
    }
    for (int j = 0; j < 3; ++j)
    {
      offset -= map[i][j] * reference.O[j];
    }
    map[i][3] = offset;
  }
}

double
Milliseconds(std::chrono::steady_clock::time_point since)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}
} // namespace

detail::EmptySpaceGrid &
DependentRenderingImageFilter::UpdateGrid(GridCache & cache, const VolumeType * image)
{
  if (cache.Source != image || cache.Time != image->GetMTime() || !cache.Grid.IsBuilt())
  {
    cache.Grid.Build(MakeView(image));
    cache.Source = image;
    cache.Time = image->GetMTime();
  }
  return cache.Grid;
}

const ClassificationTable &
DependentRenderingImageFilter::UpdateTable(TableCache & cache, const TransferFunction & function, double floorPerMm)
{
  const bool same = cache.Function == &function && cache.Time == function.GetMTime() && cache.Step == m_Step &&
                    cache.Floor == floorPerMm &&
                    cache.Phong.Ambient == m_Phong.Ambient && cache.Phong.Diffuse == m_Phong.Diffuse &&
                    cache.Phong.Specular == m_Phong.Specular && cache.Phong.Exponent == m_Phong.Exponent;
  if (!same)
  {
    cache.Table.Build(function, m_Phong, m_Step, ClassificationTable::kDefaultEntries, floorPerMm);
    cache.Floor = floorPerMm;
    cache.Function = &function;
    cache.Time = function.GetMTime();
    cache.Step = m_Step;
    cache.Phong = m_Phong;
  }
  return cache.Table;
}

void
DependentRenderingImageFilter::GenerateData()
{
  const auto start = std::chrono::steady_clock::now();
  const VolumeType * reference = this->GetReferenceImage();
  const VolumeType * dependent = m_Mode == ModeEnum::Reference ? nullptr : this->GetDependentImage();

  RGBAImageType * refOut = this->GetReferenceOutput();
  RGBAImageType * depOut = this->GetDependentOutput();
  FloatImageType * depthOut = this->GetTerminationDepthOutput();
  PointImageType * pointOut = this->GetTerminationPointOutput();
  for (auto * out : { static_cast<itk::ImageBase<2> *>(refOut), static_cast<itk::ImageBase<2> *>(depOut),
                      static_cast<itk::ImageBase<2> *>(depthOut), static_cast<itk::ImageBase<2> *>(pointOut) })
  {
    out->SetBufferedRegion(out->GetRequestedRegion());
  }
  refOut->Allocate();
  depOut->Allocate();
  depthOut->Allocate();
  pointOut->Allocate();

  const bool color = m_Mode == ModeEnum::Fused || m_Mode == ModeEnum::Reference || m_ReferenceColorRequired;
  const bool shade = color && m_Shading;

  const ClassificationTable & referenceTable =
    UpdateTable(m_ReferenceTable, *m_ReferenceTransferFunction, m_ReferenceOpacityFloor);
  const ClassificationTable & dependentTable =
    dependent ? UpdateTable(m_DependentTable, *m_DependentTransferFunction, m_DependentOpacityFloor)
              : m_DependentTable.Table;
  RenderContext c;
  FillContext(c, *this, reference, &referenceTable, dependent, &dependentTable);
  if (shade)
  {
    if (m_ReferenceFlat.Source != reference || m_ReferenceFlat.Time != reference->GetMTime())
    {
      m_ReferenceFlat.Threshold = FlatGradientThreshold(reference);
      m_ReferenceFlat.Source = reference;
      m_ReferenceFlat.Time = reference->GetMTime();
    }
    c.ReferenceFlat = FlatGradient(m_ReferenceFlat.Threshold);
  }
  const bool over = m_DependentCompositing == DependentCompositingEnum::Over;
  m_ReferenceEmptyFraction = 0.0;
  m_DependentEmptyFraction = 0.0;
  if (m_EmptySpaceSkipping)
  {
    detail::EmptySpaceGrid & grid = UpdateGrid(m_ReferenceGrid, reference);
    grid.Classify(referenceTable, c.Reference);
    m_ReferenceEmptyFraction = grid.EmptyFraction();
    // A grid without an empty block or a transparent cell only costs lookups.
    c.ReferenceGrid = m_ReferenceEmptyFraction > 0.0 || grid.HasTransparentCells() ? &grid : nullptr;
  }
  const detail::EmptySpaceGrid * ownGrid = nullptr; // the dependent's classified grid, if any
  if (dependent)
  {
    if (m_EmptySpaceSkipping && c.HasDependent && over)
    {
      detail::EmptySpaceGrid & grid = UpdateGrid(m_DependentGrid, dependent);
      grid.Classify(dependentTable, c.Dependent);
      m_DependentEmptyFraction = grid.EmptyFraction();
      c.DependentGrid = m_DependentEmptyFraction > 0.0 || grid.HasTransparentCells() ? &grid : nullptr;
      ownGrid = &grid;
    }
    if (c.SameGrid && c.ReferenceGrid && c.DependentGrid)
    {
      m_PairGrid.Combine(*c.ReferenceGrid, *c.DependentGrid);
      c.PairGrid = m_PairGrid.EmptyFraction() > 0.0 ? &m_PairGrid : nullptr;
    }
  }
  m_ReferenceSamples = 0;
  m_DependentSamples = 0;

  const bool limited = m_Mode == ModeEnum::Fused || m_Mode == ModeEnum::Dependent;
  const bool searchDepth = m_SearchDepth < HUGE_VAL;
  const long searchSamples = SearchDepthSamples(m_SearchDepth, m_Step);
  // The search depth and the comparison compositings need the whole reference ray first.
  const bool singlePass =
    limited && c.HasDependent && m_DepthLimit == DepthLimitEnum::SinglePass && over && !searchDepth;
  m_UsedSinglePass = singlePass;
  const bool vectorized = m_Vectorized && HasAVX2() && BatchLocatable(c.Reference);
  c.Batched = vectorized && singlePass && c.SameGrid && c.PairGrid;
  // The dependent on its own grid (through a transform; or on the reference's, where the pair's
  // grid has no empty block or the dependent's nothing to skip): both volumes located four lanes
  // wide, each in its own index space.
  c.BatchedOwnGrid =
    vectorized && singlePass && !c.Batched && c.ReferenceGrid && ownGrid && BatchLocatable(c.Dependent);
  if (c.BatchedOwnGrid)
  {
    // The dependent's grid in the reference's layout: cells as fine as the reference's, and
    // leaps and one footprint over the pair's grid, as on one voxel grid.
    double map[3][4];
    ReferenceToDependent(c.Reference, c.Dependent, map);
    m_DependentMappedGrid.MapFrom(*ownGrid, c.Dependent, c.Reference, map, dependentTable);
    c.DependentMappedGrid = &m_DependentMappedGrid;
    c.DependentOwnCells = m_DependentMappedGrid.HasFineCells() ? nullptr : ownGrid;
    m_PairGrid.Combine(*c.ReferenceGrid, m_DependentMappedGrid);
    c.PairGrid = &m_PairGrid;
  }
  c.BatchedReference = vectorized && !singlePass && c.ReferenceGrid;
  m_UsedVectorized = c.Batched || c.BatchedOwnGrid || c.BatchedReference;

  // Where each pixel's ray may first meet something: the view changes every frame, so these do.
  const bool parallel = this->GetMultiThreader()->GetMaximumNumberOfThreads() > 1;
  if (singlePass && c.PairGrid)
  {
    // The single pass on one voxel grid starts at the nearer of the two: the pair's footprint.
    m_ReferenceFootprint.Compute(*c.PairGrid, c.Reference, c.Frame, c.ReferenceGrid,
                                 c.DependentMappedGrid ? c.DependentMappedGrid : c.DependentGrid, parallel,
                                 m_Vectorized);
    c.ReferenceFootprint = &m_ReferenceFootprint;
    c.DependentFootprint = &m_ReferenceFootprint;
  }
  else
  {
    if (c.ReferenceGrid)
    {
      m_ReferenceFootprint.Compute(*c.ReferenceGrid, c.Reference, c.Frame, c.ReferenceGrid, nullptr, parallel,
                                   m_Vectorized);
      c.ReferenceFootprint = &m_ReferenceFootprint;
    }
    if (c.DependentGrid && c.HasDependent)
    {
      m_DependentFootprint.Compute(*c.DependentGrid, c.Dependent, c.Frame, c.DependentGrid, nullptr, parallel,
                                   m_Vectorized);
      c.DependentFootprint = &m_DependentFootprint;
    }
  }
  m_PrecomputeMilliseconds = Milliseconds(start);
  const long width = static_cast<long>(m_Size[0]);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  itk::RGBAPixel<float> * refBuffer = refOut->GetBufferPointer();
  itk::RGBAPixel<float> * depBuffer = depOut->GetBufferPointer();
  float * depthBuffer = depthOut->GetBufferPointer();
  itk::Vector<float, 3> * pointBuffer = pointOut->GetBufferPointer();
  // The termination sample per pixel, handed from the reference pass to the dependent pass when
  // there is one (the single pass needs none: 8 bytes a pixel written for nothing).
  const bool dependentPassFollows = c.HasDependent && !singlePass;
  const std::size_t pixels = static_cast<std::size_t>(m_Size[0]) * m_Size[1];
  std::vector<long> termination(dependentPassFollows ? pixels : 0, -1);
  // The reference surface per pixel, only for the search depth.
  std::vector<long> surfaces(searchDepth ? pixels : 0, -1);

  auto store = [&](long at, const PixelRay & r, long term, const Accumulator & ref) {
    itk::RGBAPixel<float> & p = refBuffer[at];
    p[0] = ref.R;
    p[1] = ref.G;
    p[2] = ref.B;
    p[3] = ref.A;
    if (dependentPassFollows)
    {
      termination[at] = term;
    }
    if (term >= 0)
    {
      const double t = r.Samples.T0 + static_cast<double>(term) * r.Samples.Step;
      depthBuffer[at] = static_cast<float>(static_cast<double>(term) * r.Samples.Step);
      for (int i = 0; i < 3; ++i)
      {
        pointBuffer[at][i] = static_cast<float>(r.Origin[i] + t * c.Direction[i]);
      }
    }
    else
    {
      depthBuffer[at] = nan;
      pointBuffer[at].Fill(nan);
    }
  };
  // A dependent visible everywhere is "defined" (alpha > 0) wherever its ray composites a sample
  // of its domain; where only the opacity floor made the ray transparent it keeps a token alpha,
  // so that the fusion's saturation does not flip (its colour, premultiplied, stays 0).
  bool keepDefined = false;
  if (dependent && dependentTable.IsFloored())
  {
    if (m_DependentRange.Source != dependent || m_DependentRange.Time != dependent->GetMTime())
    {
      // The finite values of the dependent (a scan, kept until the image changes).
      double lo, hi; // NaN without finite values: IsPositiveOver is then false
      FiniteRange(dependent, lo, hi);
      m_DependentRange = { dependent, dependent->GetMTime(), lo, hi };
    }
    // Every sample of the dependent is visible without the floor: its ray is defined wherever it
    // composites one.
    keepDefined = dependentTable.IsPositiveOver(m_DependentRange.Lower, m_DependentRange.Upper);
  }
  // term: the reference's termination sample or -1; surface: FindSurface's (search depth).
  auto markDefined = [&](const PixelRay & r, long term, long surface, Accumulator & dep) {
    if (!keepDefined || !r.Hit || dep.A > 0.0f)
    {
      return;
    }
    long first, last;
    VisibleDependentRange(r, limited, term, searchDepth, surface, searchSamples, first, last);
    for (int g = 0; g < r.Segments; ++g)
    {
      if (std::max(r.SegmentFirst[g], first) <= std::min(r.SegmentLast[g], last))
      {
        dep.A = kDefinedAlpha;
        return;
      }
    }
  };
  auto storeDependent = [&](long at, const Accumulator & dep) {
    itk::RGBAPixel<float> & p = depBuffer[at];
    p[0] = dep.R;
    p[1] = dep.G;
    p[2] = dep.B;
    p[3] = dep.A;
  };

  // A pixel whose footprints say its ray meets no visible block gets what a ray missing the
  // domain gets, without setting the ray up: in the preview that is about half of them. The
  // search depth looks for a surface regardless of opacity, so it sets up every ray.
  const bool footprintsCoverPass =
    c.ReferenceFootprint && !searchDepth && (!singlePass || c.DependentFootprint);
  // The single pass on one voxel grid has one footprint for both: asked once.
  const bool secondFootprint = singlePass && c.DependentFootprint != c.ReferenceFootprint;
  auto meetsNothing = [&](unsigned int column, unsigned int row) {
    return footprintsCoverPass && !c.ReferenceFootprint->Meets(column, row) &&
           (!secondFootprint || !c.DependentFootprint->Meets(column, row));
  };
  const PixelRay missed{};
  auto referencePass = [&](const itk::ImageRegion<2> & region) {
    if (m_Cancelled)
      return; // Cancel(): the pieces not yet started are skipped
    uint64_t samples = 0;
    uint64_t depSamples = 0;
    const long i0 = region.GetIndex(0), j0 = region.GetIndex(1);
    const long i1 = i0 + static_cast<long>(region.GetSize(0)), j1 = j0 + static_cast<long>(region.GetSize(1));
    for (long j = j0; j < j1; ++j)
    {
      for (long i = i0; i < i1; ++i)
      {
        const long at = j * width + i;
        if (meetsNothing(static_cast<unsigned int>(i), static_cast<unsigned int>(j)))
        {
          store(at, missed, -1, Accumulator());
          Accumulator dep;
          if (keepDefined && c.HasDependent)
          {
            markDefined(SetUpRay(c, static_cast<unsigned int>(i), static_cast<unsigned int>(j)), -1, -1, dep);
          }
          storeDependent(at, dep);
          continue;
        }
        const PixelRay r = SetUpRay(c, static_cast<unsigned int>(i), static_cast<unsigned int>(j));
        Accumulator ref;
        Accumulator dep;
        long term = -1;
        if (r.Hit)
        {
          if (singlePass)
          {
            term = c.Batched          ? TraceBothSameGridRayBatched(c, r, color, shade, ref, dep, samples, depSamples)
                   : c.BatchedOwnGrid ? TraceBothRayBatched(c, r, color, shade, ref, dep, samples, depSamples)
                   : c.PairGrid       ? TraceBothSameGridRay(c, r, color, shade, ref, dep, samples, depSamples)
                                      : TraceBothRay(c, r, color, shade, ref, dep, samples, depSamples);
          }
          else
          {
            term = c.BatchedReference ? TraceReferenceRayBatched(c, r, color, shade, ref, samples)
                                      : TraceReferenceRay(c, r, color, shade, ref, samples);
          }
        }
        if (searchDepth && r.Hit)
        {
          surfaces[at] = FindSurface(c, r, samples);
        }
        store(at, r, term, ref);
        if (singlePass)
        {
          markDefined(r, term, -1, dep);
        }
        storeDependent(at, dep);
      }
    }
    m_ReferenceSamples += samples;
    m_DependentSamples += depSamples;
  };

  // As meetsNothing, for the dependent's own pass: "over" composites only visible blocks.
  const bool dependentOver = c.DependentFootprint && m_DependentCompositing == DependentCompositingEnum::Over;
  auto dependentPass = [&](const itk::ImageRegion<2> & region) {
    if (m_Cancelled)
      return; // Cancel(): the pieces not yet started are skipped
    uint64_t samples = 0;
    const long i0 = region.GetIndex(0), j0 = region.GetIndex(1);
    const long i1 = i0 + static_cast<long>(region.GetSize(0)), j1 = j0 + static_cast<long>(region.GetSize(1));
    for (long j = j0; j < j1; ++j)
    {
      for (long i = i0; i < i1; ++i)
      {
        const long at = j * width + i;
        if (dependentOver && !c.DependentFootprint->Meets(static_cast<unsigned int>(i), static_cast<unsigned int>(j)))
        {
          Accumulator dep;
          if (keepDefined)
          {
            markDefined(SetUpRay(c, static_cast<unsigned int>(i), static_cast<unsigned int>(j)), termination[at],
                        searchDepth ? surfaces[at] : -1, dep);
          }
          storeDependent(at, dep);
          continue;
        }
        const PixelRay r = SetUpRay(c, static_cast<unsigned int>(i), static_cast<unsigned int>(j));
        Accumulator dep;
        if (r.Hit)
        {
          long first, last;
          VisibleDependentRange(r, limited, termination[at], searchDepth, searchDepth ? surfaces[at] : -1,
                                searchSamples, first, last);
          switch (m_DependentCompositing)
          {
            case DependentCompositingEnum::Over:
              TraceDependentSegments(c, r, first, last, dep, samples);
              markDefined(r, termination[at], searchDepth ? surfaces[at] : -1, dep);
              break;
            case DependentCompositingEnum::Intermix:
              TraceIntermix(c, r, dep, samples);
              break;
            case DependentCompositingEnum::Maximum:
            case DependentCompositingEnum::Average:
            {
              const DependentStatistics st = GatherDependent(c, r, first, last, samples);
              if (st.Count > 0)
              {
                const double v = m_DependentCompositing == DependentCompositingEnum::Maximum
                                   ? st.Maximum
                                   : st.Sum / static_cast<double>(st.Count);
                float e[4];
                dependentTable.UnshadedAt(dependentTable.Position(static_cast<float>(v)), e);
                dep.R = e[1];
                dep.G = e[2];
                dep.B = e[3];
                dep.A = 1.0f;
              }
              break;
            }
          }
        }
        storeDependent(at, dep);
      }
    }
    m_DependentSamples += samples;
  };

  const itk::ImageRegion<2> region = refOut->GetRequestedRegion();
  // The filter's work units, as ImageSource hands them to its threader: without this the passes
  // split the picture into the threader's default (8 pieces of rays of unequal length, so two
  // threads spent 4.5% of their time in a 512x512 frame's pass waiting).
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  const auto startReference = std::chrono::steady_clock::now();
  this->GetMultiThreader()->ParallelizeImageRegion<2>(region, referencePass, this);
  m_ReferencePassMilliseconds = Milliseconds(startReference);
  m_DependentPassMilliseconds = 0.0;
  if (dependentPassFollows)
  {
    const auto startDependent = std::chrono::steady_clock::now();
    this->GetMultiThreader()->ParallelizeImageRegion<2>(region, dependentPass, this);
    m_DependentPassMilliseconds = Milliseconds(startDependent);
  }
  if (m_Cancelled)
  {
    m_Cancelled = false;
    throw itk::ProcessAborted(__FILE__, __LINE__); // every started piece has finished
  }
}


DependentRenderingImageFilter::PickResult
DependentRenderingImageFilter::Pick(unsigned int column, unsigned int row)
{
  this->UpdateOutputInformation();
  this->VerifyPreconditions();
  if (column >= m_Size[0] || row >= m_Size[1])
  {
    itkExceptionMacro("pixel " << column << "," << row << " is outside the " << m_Size[0] << "x" << m_Size[1]
                               << " picture");
  }
  const VolumeType * reference = this->GetReferenceImage();
  const VolumeType * dependent = m_Mode == ModeEnum::Reference ? nullptr : this->GetDependentImage();
  ClassificationTable referenceTable, dependentTable;
  referenceTable.Build(*m_ReferenceTransferFunction, m_Phong, m_Step);
  if (dependent)
  {
    dependentTable.Build(*m_DependentTransferFunction, m_Phong, m_Step);
  }
  RenderContext c;
  FillContext(c, *this, reference, &referenceTable, dependent, &dependentTable);
  c.HasDependent = dependent != nullptr; // values are reported even where the dependent is transparent
  const PixelRay r = SetUpRay(c, column, row);
  PickResult result;
  if (!r.Hit)
  {
    return result;
  }
  result.Hit = true;
  uint64_t samples = 0;
  Accumulator acc;
  const long term = TraceReferenceRay(c, r, false, false, acc, samples);
  result.SurfaceSample = FindSurface(c, r, samples);
  if (term >= 0)
  {
    result.Terminated = true;
    result.DepthMm = static_cast<double>(term) * r.Samples.Step;
    const double t = r.Samples.T0 + result.DepthMm;
    for (int i = 0; i < 3; ++i)
    {
      result.TerminationPoint[i] = r.Origin[i] + t * c.Direction[i];
    }
  }
  if (dependent)
  {
    const bool limited = m_Mode == ModeEnum::Fused || m_Mode == ModeEnum::Dependent;
    const bool searchDepth = m_SearchDepth < HUGE_VAL;
    long first, last;
    VisibleDependentRange(r, limited, term, searchDepth, result.SurfaceSample,
                          SearchDepthSamples(m_SearchDepth, m_Step), first, last);
    const DependentStatistics st = GatherDependent(c, r, first, last, samples);
    result.DependentCount = st.Count;
    if (st.Count > 0)
    {
      result.DependentMaximum = st.Maximum;
      result.DependentMean = st.Sum / static_cast<double>(st.Count);
    }
  }
  return result;
}

} // namespace depvr
