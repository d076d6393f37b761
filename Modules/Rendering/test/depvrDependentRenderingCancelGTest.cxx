// DependentRenderingImageFilter::Cancel (Python's Ctrl-C): a cancelled update stops between
// pieces of the picture, throws itk::ProcessAborted, and leaves the filter able to render again.
#include "depvrDependentRenderingImageFilter.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrTestVolumes.h"
#include "itkCommand.h"
#include "itkMultiThreaderBase.h"
#include "gtest/gtest.h"
#include <cmath>

using namespace depvr;
using namespace depvr::testing;

namespace
{
/** Cancels the filter at its first progress event (the end of the first piece) and counts events. */
class CancelAtFirstProgress : public itk::Command
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CancelAtFirstProgress);
  using Self = CancelAtFirstProgress;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  DependentRenderingImageFilter * Filter = nullptr;
  bool Enabled = true;
  unsigned int Events = 0;
  void
  Execute(itk::Object * caller, const itk::EventObject & event) override
  {
    Execute(static_cast<const itk::Object *>(caller), event);
  }
  void
  Execute(const itk::Object *, const itk::EventObject &) override
  {
    ++Events;
    if (Enabled && Events == 1)
      Filter->Cancel();
  }

protected:
  CancelAtFirstProgress() = default;
};

VolumeType::Pointer
Ball()
{
  return MakeVolume({ { 24, 24, 24 } }, { { 1.0, 1.0, 1.0 } }, [](const VolumeType::PointType & p) {
    return static_cast<float>(std::max(0.0, 10.0 - std::hypot(p[0], p[1], p[2])));
  });
}
} // namespace

TEST(DependentRenderingImageFilter, CancelStopsBetweenPiecesAndTheNextUpdateRenders)
{
  const auto ball = Ball();
  auto ramp = Ramp(0.0, 0.0, 10.0, 0.5);
  auto filter = MakeFilter(ball, ball, ramp, ramp, 64, 64, 0.5);
  filter->SetNumberOfWorkUnits(64); // one piece per row: many chances to stop
  auto observer = CancelAtFirstProgress::New();
  observer->Filter = filter;
  filter->AddObserver(itk::ProgressEvent(), observer);
  EXPECT_THROW(filter->Update(), itk::ProcessAborted);
  // The pieces not started when it was cancelled were skipped: fewer samples than the picture takes.
  const auto cancelledSamples = filter->GetReferenceSampleCount();

  observer->Enabled = false;
  filter->Modified();
  filter->Update();
  EXPECT_LT(cancelledSamples, filter->GetReferenceSampleCount() / 2);

  // The same picture as a filter that was never cancelled.
  auto fresh = MakeFilter(ball, ball, ramp, ramp, 64, 64, 0.5);
  fresh->SetNumberOfWorkUnits(64);
  fresh->Update();
  EXPECT_TRUE(SameBits(filter->GetReferenceOutput(), fresh->GetReferenceOutput()));
  EXPECT_TRUE(SameBits(filter->GetDependentOutput(), fresh->GetDependentOutput()));
}
