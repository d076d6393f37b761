// Leak check (issue 5): 200 renders through the filter in-process. Under the sanitizer build
// (make test-sanitize) LeakSanitizer reports any leak at exit; in every build the heap in use
// must not grow between the 20th and the 200th render (glibc mallinfo2).
#include "depvrStressHelpers.h"
#include <malloc.h>

using namespace depvr;
using namespace depvr::stress;

TEST(Leak, TwoHundredRendersDoNotGrowTheHeap)
{
  auto v = MakeVolume({ 16, 16, 16 }, { 1, 1, 1 }, [](const VolumeType::IndexType & i, const VolumeType::PointType &) {
    return static_cast<float>((i[0] * i[1] + i[2]) % 7) / 7.0f;
  });
  auto tf = Ramp(0.0, 0.0, 1.0, 0.4);
  RenderSetup s;
  s.Width = s.Height = 32;
  s.Shading = true;
  std::size_t warm = 0;
  for (int frame = 0; frame < 200; ++frame)
  {
    s.Azimuth = frame * 1.8;
    s.RenderMode = frame % 2 ? Mode::Fused : Mode::Dependent;
    auto f = Render(v, v, tf, tf, s);
    ASSERT_EQ(f->GetReferenceOutput()->GetBufferedRegion().GetNumberOfPixels(), 32u * 32u);
    if (frame == 19)
      warm = mallinfo2().uordblks;
  }
  const std::size_t end = mallinfo2().uordblks;
  std::cout << "heap in use after 20 renders " << warm << " B, after 200 " << end << " B" << std::endl;
  EXPECT_LE(end, warm + (std::size_t{ 256 } << 10)); // 256 KiB of slack for allocator noise
}
