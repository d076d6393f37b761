#include "depvrHSVFusionImageFilter.h"

#include "depvrCPU.h"
#include <algorithm>
#include <cmath>
#include <immintrin.h>

namespace depvr
{
namespace
{
double
Clamp01(double x)
{
  return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
}

// The bodies of HSVToRGB and HSVFusionColor, for the filter's row loop to inline.
inline std::array<double, 3>
ToRGB(double hue, double s, double v)
{
  // fmod is exact, and so are its shortcuts here: x itself below the modulus, and hp - 2 or
  // hp - 4 on [2, 6) (Sterbenz). The fused hues (0 to 240) all take them: two fmod calls were a
  // third of a fused pixel's cost.
  double h = hue >= 0.0 && hue < 360.0 ? hue : std::fmod(hue, 360.0);
  if (h < 0.0)
  {
    h += 360.0;
  }
  const double c = v * s;
  const double hp = h / 60.0;
  double wrapped;
  if (hp >= 0.0 && hp < 2.0)
  {
    wrapped = hp;
  }
  else if (hp >= 2.0 && hp < 4.0)
  {
    wrapped = hp - 2.0;
  }
  else if (hp >= 4.0 && hp < 6.0)
  {
    wrapped = hp - 4.0;
  }
  else
  {
    wrapped = std::fmod(hp, 2.0);
  }
  const double x = c * (1.0 - std::abs(wrapped - 1.0));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hp) % 6)
  {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  const double m = v - c;
  return { { r + m, g + m, b + m } };
}

inline std::array<double, 3>
FusionColor(double value, double dependentGrey, bool dependentDefined, double saturation)
{
  const double v = std::isnan(value) ? 0.0 : Clamp01(value);
  const double g = std::isnan(dependentGrey) ? 0.0 : Clamp01(dependentGrey);
  const double s = dependentDefined ? Clamp01(saturation) : 0.0;
  if (s == 0.0)
  {
    // Grey, whatever the hue: the conversion's chroma and its parts are 0, so each channel is
    // 0 + v (which makes -0 +0). A shortcut for the pixels (about half of a 3D picture's) where
    // the dependent is undefined.
    const double grey = 0.0 + v;
    return { { grey, grey, grey } };
  }
  return ToRGB(240.0 * (1.0 - g), s, v);
}

/** Clamp01 four lanes wide, by the same comparisons (so -0 stays -0), and NaN to 0 as
 * FusionColor's inputs. */
__attribute__((target("avx2"), always_inline)) inline __m256d
ClampFour(__m256d x)
{
  const __m256d zero = _mm256_setzero_pd();
  const __m256d one = _mm256_set1_pd(1.0);
  __m256d c = _mm256_blendv_pd(x, one, _mm256_cmp_pd(x, one, _CMP_GT_OQ));
  c = _mm256_blendv_pd(c, zero, _mm256_cmp_pd(x, zero, _CMP_LT_OQ));
  return _mm256_blendv_pd(c, zero, _mm256_cmp_pd(x, x, _CMP_UNORD_Q));
}

__attribute__((target("avx2"), always_inline)) inline __m256d
LuminanceFour(__m256d r, __m256d g, __m256d b)
{
  const __m256d rg =
    _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(0.2126), r), _mm256_mul_pd(_mm256_set1_pd(0.7152), g));
  return _mm256_add_pd(rg, _mm256_mul_pd(_mm256_set1_pd(0.0722), b));
}

/** A premultiplied channel over the background: c + (1 - a) b. */
__attribute__((target("avx2"), always_inline)) inline __m256d
OverFour(__m128 channel, __m256d transmit, double background)
{
  return _mm256_add_pd(_mm256_cvtps_pd(channel), _mm256_mul_pd(transmit, _mm256_set1_pd(background)));
}

/** FuseRow for four pixels (AVX2, four doubles a register): FusionColor's operations in its
 * order, its switch as blends, so the same bits. The fused hue lies in [0, 240]
 * (the grey level is clamped), so ToRGB's range tests always take their first branches, and the
 * sector (0 to 4) is the count of the thresholds 1, 2, 3 and 4 that hp reaches. */
__attribute__((target("avx2"))) void
FuseFour(const itk::RGBAPixel<float> * reference, const itk::RGBAPixel<float> * dependent,
         itk::RGBPixel<float> * output, const double background[3], double saturation)
{
  __m128 r0 = _mm_loadu_ps(reference[0].GetDataPointer()), r1 = _mm_loadu_ps(reference[1].GetDataPointer());
  __m128 r2 = _mm_loadu_ps(reference[2].GetDataPointer()), r3 = _mm_loadu_ps(reference[3].GetDataPointer());
  _MM_TRANSPOSE4_PS(r0, r1, r2, r3); // the four pixels' R, G, B and A
  __m128 d0 = _mm_loadu_ps(dependent[0].GetDataPointer()), d1 = _mm_loadu_ps(dependent[1].GetDataPointer());
  __m128 d2 = _mm_loadu_ps(dependent[2].GetDataPointer()), d3 = _mm_loadu_ps(dependent[3].GetDataPointer());
  _MM_TRANSPOSE4_PS(d0, d1, d2, d3);
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  const __m256d transmit = _mm256_sub_pd(one, _mm256_cvtps_pd(r3));
  const __m256d value = LuminanceFour(OverFour(r0, transmit, background[0]),
                                      OverFour(r1, transmit, background[1]),
                                      OverFour(r2, transmit, background[2]));
  const __m256d defined = _mm256_cmp_pd(_mm256_cvtps_pd(d3), zero, _CMP_GT_OQ);
  const __m256d grey =
    _mm256_and_pd(defined, LuminanceFour(_mm256_cvtps_pd(d0), _mm256_cvtps_pd(d1), _mm256_cvtps_pd(d2)));
  // FusionColor, then ToRGB(240 (1 - g), s, v).
  const __m256d v = ClampFour(value);
  const __m256d g = ClampFour(grey);
  const __m256d s = _mm256_and_pd(defined, _mm256_set1_pd(Clamp01(saturation)));
  const __m256d hue = _mm256_mul_pd(_mm256_set1_pd(240.0), _mm256_sub_pd(one, g));
  const __m256d hp = _mm256_div_pd(hue, _mm256_set1_pd(60.0));
  const __m256d c = _mm256_mul_pd(v, s);
  const __m256d ge1 = _mm256_cmp_pd(hp, one, _CMP_GE_OQ);
  const __m256d ge2 = _mm256_cmp_pd(hp, _mm256_set1_pd(2.0), _CMP_GE_OQ);
  const __m256d ge3 = _mm256_cmp_pd(hp, _mm256_set1_pd(3.0), _CMP_GE_OQ);
  const __m256d ge4 = _mm256_cmp_pd(hp, _mm256_set1_pd(4.0), _CMP_GE_OQ);
  __m256d wrapped = _mm256_blendv_pd(hp, _mm256_sub_pd(hp, _mm256_set1_pd(2.0)), ge2);
  wrapped = _mm256_blendv_pd(wrapped, _mm256_sub_pd(hp, _mm256_set1_pd(4.0)), ge4);
  const __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  const __m256d distance = _mm256_and_pd(magnitude, _mm256_sub_pd(wrapped, one)); // |wrapped - 1|
  const __m256d x = _mm256_mul_pd(c, _mm256_sub_pd(one, distance));
  // Sectors 0 to 4: (c, x, 0), (x, c, 0), (0, c, x), (0, x, c), (x, 0, c).
  const __m256d red = _mm256_blendv_pd(_mm256_blendv_pd(_mm256_blendv_pd(c, x, ge1), zero, ge2), x, ge4);
  const __m256d green =
    _mm256_blendv_pd(_mm256_blendv_pd(_mm256_blendv_pd(x, c, ge1), x, ge3), zero, ge4);
  const __m256d blue = _mm256_blendv_pd(_mm256_blendv_pd(zero, x, ge2), c, ge3);
  // Where s is +-0 this gives FusionColor's shortcut, 0 + v in every channel: c and x are signed
  // zeros there, so each channel is v where v > 0 and +0 where v is +0 or -0.
  const __m256d m = _mm256_sub_pd(v, c);
  alignas(16) float out[3][4];
  _mm_store_ps(out[0], _mm256_cvtpd_ps(_mm256_add_pd(red, m)));
  _mm_store_ps(out[1], _mm256_cvtpd_ps(_mm256_add_pd(green, m)));
  _mm_store_ps(out[2], _mm256_cvtpd_ps(_mm256_add_pd(blue, m)));
  for (int l = 0; l < 4; ++l)
  {
    output[l][0] = out[0][l];
    output[l][1] = out[1][l];
    output[l][2] = out[2][l];
  }
}
} // namespace

std::array<double, 3>
HSVToRGB(double hue, double s, double v)
{
  return ToRGB(hue, s, v);
}

std::array<double, 3>
HSVFusionColor(double value, double dependentGrey, bool dependentDefined, double saturation)
{
  return FusionColor(value, dependentGrey, dependentDefined, saturation);
}

void
HSVFusionImageFilter::FuseRow(const InputPixelType * reference, const InputPixelType * dependent,
                              OutputPixelType * output, itk::SizeValueType n) const
{
  const ColorType & background = this->GetBackground();
  itk::SizeValueType x = 0;
  if (HasAVX2())
  {
    for (; x + 4 <= n; x += 4)
    {
      FuseFour(reference + x, dependent + x, output + x, background.data(), m_Saturation);
    }
  }
  for (; x < n; ++x)
  {
    const InputPixelType & r = reference[x];
    const InputPixelType & d = dependent[x];
    const double transmit = 1.0 - r[3];
    const double value = Luminance(r[0] + transmit * background[0], r[1] + transmit * background[1],
                                   r[2] + transmit * background[2]);
    // The dependent's grey level only where it is defined: elsewhere the hue is not used.
    const bool defined = d[3] > 0.0f;
    const double grey = defined ? Luminance(d[0], d[1], d[2]) : 0.0;
    const auto rgb = FusionColor(value, grey, defined, m_Saturation);
    OutputPixelType & p = output[x];
    p[0] = static_cast<float>(rgb[0]);
    p[1] = static_cast<float>(rgb[1]);
    p[2] = static_cast<float>(rgb[2]);
  }
}

void
HSVFusionImageFilter::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Saturation: " << m_Saturation << '\n';
}

} // namespace depvr
