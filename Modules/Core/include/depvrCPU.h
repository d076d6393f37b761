#ifndef depvrCPU_h
#define depvrCPU_h

namespace depvr
{
/** Whether the CPU runs the AVX2 code paths (checked once; x86-64's baseline is SSE2). Each such
 * path computes the same bits as the scalar code it stands in for. */
inline bool
HasAVX2()
{
  static const bool has = __builtin_cpu_supports("avx2") != 0;
  return has;
}
} // namespace depvr

#endif
