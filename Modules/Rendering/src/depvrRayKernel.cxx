#include "depvrRayKernel.h"

namespace depvr
{
namespace detail
{
void
ComputeFaceCellDifferences(const VolumeView & v, const Cell & c, CellGradients & out)
{
  const float * d = v.Data;
  for (int a = 0; a < 3; ++a)
  {
    const long n = v.Size[a];
    if (n < 2)
    {
      for (int q = 0; q < 8; ++q)
      {
        (&out.Row[a][0][0][0])[q] = 0.0f;
      }
      continue;
    }
    const int b1 = (a + 1) % 3, b2 = (a + 2) % 3;
    const long i0 = c.I[a];
    const long i1 = i0 + 1;
    const long im = i0 > 0 ? i0 - 1 : i0;
    const long i2 = i1 < n - 1 ? i1 + 1 : i1;
    // 1 / (i1 - im) and 1 / (i2 - i0): exactly 0.5 inside, 1 on a face.
    const float inv0 = i0 > 0 ? 0.5f : 1.0f;
    const float inv1 = i1 < n - 1 ? 0.5f : 1.0f;
    const long s = v.Stride[a];
    const long base = c.Base - i0 * s; // the row's voxel at index 0 along axis a
    for (int q1 = 0; q1 < 2; ++q1)
    {
      for (int q2 = 0; q2 < 2; ++q2)
      {
        const long at = base + (q1 ? c.D[b1] : 0) + (q2 ? c.D[b2] : 0);
        const float dm = d[at + im * s], d0 = d[at + i0 * s], d1 = d[at + i1 * s], d2 = d[at + i2 * s];
        out.Row[a][q1][q2][0] = (d1 - dm) * inv0;
        out.Row[a][q1][q2][1] = (d2 - d0) * inv1;
      }
    }
  }
}


} // namespace detail
} // namespace depvr
