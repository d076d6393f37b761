#ifndef depvrClassificationTable_h
#define depvrClassificationTable_h

#include "depvrTransferFunction.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>
#include <cstdint>
#include <emmintrin.h>

namespace depvr
{
/** \class ClassificationTable
 * \brief A transfer function sampled once per render on a uniform grid of values, for the
 * renderer's inner loop (no virtual call, no allocation per sample).
 *
 * Each entry holds the opacity per mm, the opacity of one step of the current length
 * (alpha_d = 1 - (1 - alpha)^d, DESIGN.md 2), the unshaded colour and the Phong colours.
 * Lookups interpolate linearly between entries and clamp outside the range; a NaN value
 * reads the first entry. Immutable after Build, so threads share it.
 *
 * \ingroup depvrCore
 * \sa TransferFunction, DependentRenderingImageFilter
 */
class ClassificationTable
{
public:
  /** Entries of a table unless Build is told otherwise (4096). */
  static constexpr unsigned int kDefaultEntries = 4096;
  /** Opacities below this (per mm) are 0: along a metre of ray they add at most 1e-4, and a
   * sigmoid, never exactly 0, would otherwise make the whole dependent domain non-empty for
   * empty-space skipping. GroundTruthRenderer applies the same floor. */
  static constexpr double kOpacityFloorPerMm = 1e-7;

  /** The opacity per mm that the renderer uses for a transfer function's value: clamped to
   * [0, 1], NaN as 0, below kOpacityFloorPerMm as 0. */
  static double
  EffectiveOpacity(double opacity, double floorPerMm = kOpacityFloorPerMm)
  {
    const double a = opacity > 0.0 ? (opacity < 1.0 ? opacity : 1.0) : 0.0;
    return a < floorPerMm ? 0.0 : a;
  }

  /** \brief One sample of the transfer function: 16 floats, four SSE lanes of four. */
  struct Entry
  {
    /** Opacity of one step of the length given to Build (0 to 1). */
    float AlphaStep;
    /** Opacity per mm, after the floor (0 to 1). */
    float AlphaPerMm;
    /** The unshaded colour (r, g, b). */
    float Color[3];
    /** The Phong ambient colour. */
    float Ambient[3];
    /** The Phong diffuse colour. */
    float Diffuse[3];
    /** The Phong specular colour. */
    float Specular[3];
    /** The Phong specular exponent. */
    float Exponent;
    /** 0; fills the entry to 16 floats. */
    float Padding;
  };

  /** Samples `function` over its value range at `entries` (at least; AlignedEntries) values, with
   * the Phong parameters and the step length stepMm (mm). With floorPerMm above
   * kOpacityFloorPerMm (--tolerance's opacity floor, ToleranceSettings) the faint opacities below it are 0 too, so that skipping leaps over faint tails. */
  void
  Build(const TransferFunction & function, const PhongParameters & phong, double stepMm,
        unsigned int entries = kDefaultEntries, double floorPerMm = kOpacityFloorPerMm)
  {
    floorPerMm = std::max(floorPerMm, kOpacityFloorPerMm);
    function.GetValueRange(m_Lower, m_Upper);
    // A range wider than the largest double (points near +-1e308) would make every sample
    // value inf or NaN: keep it finite; values beyond read the end entries.
    m_Lower = std::max(m_Lower, -0.25 * std::numeric_limits<double>::max());
    m_Upper = std::min(m_Upper, 0.25 * std::numeric_limits<double>::max());
    if (!(m_Upper > m_Lower))
    {
      m_Upper = m_Lower + 1.0;
    }
    entries = AlignedEntries(m_Lower, m_Upper, function.GetBreakpoints(), std::max(entries, 2u));
    m_Entries.resize(entries);
    m_Alpha.resize(entries);
    m_Unshaded.resize(4 * entries);
    m_Scale = (entries - 1) / (m_Upper - m_Lower);
    m_Last = static_cast<float>(entries - 1);
    m_LastIndexF = static_cast<float>(entries - 2);
    // Positions in float where the range and scale are far inside float's (every realistic
    // function): two float operations per sample instead of two conversions to double and back.
    const double big = 1e30, small = 1e-30;
    // Up to 2^24 entries, so that float holds every index exactly (PositionsOf clamps in float).
    m_FloatPosition = std::abs(m_Lower) < big && std::abs(m_Upper) < big && m_Scale > small && m_Scale < big &&
                      entries <= (1u << 24);
    m_LowerF = static_cast<float>(m_Lower);
    m_ScaleF = static_cast<float>(m_Scale);
    m_AnyOpaque = false;
    m_Floored = false;
    m_UnflooredZeros.assign(entries + 1, 0);
    m_FiniteColors = true;
    bool exponentUniform = true;
    for (unsigned int i = 0; i < entries; ++i)
    {
      const double v = m_Lower + (m_Upper - m_Lower) * i / (entries - 1);
      const Classification c = function.Evaluate(v, phong);
      Entry & e = m_Entries[i];
      // Not std::clamp: it passes NaN through (a sigmoid with a NaN slope, say); NaN is empty.
      const double a = EffectiveOpacity(c.Opacity, floorPerMm);
      const double unfloored = EffectiveOpacity(c.Opacity);
      m_UnflooredZeros[i + 1] = m_UnflooredZeros[i] + (unfloored > 0.0 ? 0u : 1u);
      m_Floored = m_Floored || (unfloored > 0.0 && a == 0.0);
      e.AlphaPerMm = static_cast<float>(a);
      e.AlphaStep = static_cast<float>(CorrectOpacity(a, stepMm));
      for (int k = 0; k < 3; ++k)
      {
        e.Color[k] = static_cast<float>(c.Color[k]);
        e.Ambient[k] = static_cast<float>(c.Ambient[k]);
        e.Diffuse[k] = static_cast<float>(c.Diffuse[k]);
        e.Specular[k] = static_cast<float>(c.Specular[k]);
      }
      e.Exponent = static_cast<float>(c.Exponent);
      e.Padding = 0.0f;
      m_Alpha[i] = e.AlphaStep;
      exponentUniform = exponentUniform && (i == 0 || e.Exponent == m_Entries[0].Exponent);
      m_Unshaded[4 * i + 0] = e.AlphaStep;
      m_Unshaded[4 * i + 1] = e.Color[0];
      m_Unshaded[4 * i + 2] = e.Color[1];
      m_Unshaded[4 * i + 3] = e.Color[2];
      m_AnyOpaque = m_AnyOpaque || a > 0.0;
      for (int k = 0; k < 3; ++k)
      {
        // Below 1e30 in magnitude: then the blend of two entries is finite too.
        m_FiniteColors = m_FiniteColors && std::abs(e.Color[k]) < 1e30f;
      }
    }
    // One exponent for the whole function (all but material maps): x^n from a table.
    m_SpecularTable.clear();
    if (exponentUniform)
    {
      m_SpecularTable.resize(kSpecularEntries + 1);
      for (unsigned int i = 0; i <= kSpecularEntries; ++i)
      {
        m_SpecularTable[i] = static_cast<float>(std::pow(static_cast<double>(i) / kSpecularEntries,
                                                          static_cast<double>(m_Entries[0].Exponent)));
      }
    }
  }

  /** The least number of entries, from `entries` up to `entries` + 63, whose spacing puts an
   * entry on as many breakpoints as one spacing can: those at fractions k / q of the range, for
   * the q up to 64 that catches most (the ends always have one). A value at such a point
   * (0:0,1:1 with colours up to 2, at v = 1) then reads the function there, not a blend with the
   * entry across the kink: that blend read opacity 0.9999 for 1, which a quarter-millimetre end
   * sample turns into 0.9, so an opaque wall needed a second sample to terminate. Points at
   * other fractions are still blended (an error below the slope change times 1/4096 of the
   * range). */
  static unsigned int
  AlignedEntries(double lower, double upper, const std::vector<double> & breakpoints, unsigned int entries)
  {
    const double span = upper - lower;
    if (breakpoints.empty() || !(span > 0.0) || !std::isfinite(span))
    {
      return entries;
    }
    unsigned int best = 1;
    std::size_t bestCount = 0;
    for (unsigned int q = 1; q <= 64; ++q)
    {
      std::size_t count = 0;
      for (double b : breakpoints)
      {
        const double r = std::min(1.0, std::max(0.0, (b - lower) / span)) * q;
        count += std::abs(r - std::round(r)) <= 1e-9 * q ? 1 : 0;
      }
      if (count > bestCount)
      {
        best = q;
        bestCount = count;
      }
    }
    const unsigned int cells = entries - 1;
    return best * ((cells + best - 1) / best) + 1;
  }

  /** n . l raised to the specular exponent: from the table when the exponent is uniform. */
  float
  Specular(float ndotl, float exponent) const
  {
    if (m_SpecularTable.empty())
    {
      return std::pow(ndotl, exponent);
    }
    const float p = ndotl * kSpecularEntries;
    unsigned int i = static_cast<unsigned int>(p);
    i = i >= kSpecularEntries ? kSpecularEntries - 1 : i;
    const float f = p - static_cast<float>(i);
    return m_SpecularTable[i] + f * (m_SpecularTable[i + 1] - m_SpecularTable[i]);
  }

  /** alpha_d = 1 - (1 - alpha)^d for opacity alpha per mm and a path of d mm. */
  static double
  CorrectOpacity(double alphaPerMm, double lengthMm)
  {
    if (alphaPerMm >= 1.0)
    {
      return lengthMm > 0.0 ? 1.0 : 0.0;
    }
    // expm1/log1p keep precision for the small opacities of thin steps.
    return -std::expm1(lengthMm * std::log1p(-alphaPerMm));
  }

  /** Continuous table position of a value; NaN maps to 0 (the comparisons fail). */
  float
  Position(float value) const
  {
    float p = m_FloatPosition ? (value - m_LowerF) * m_ScaleF : static_cast<float>((value - m_Lower) * m_Scale);
    p = p > 0.0f ? p : 0.0f;
    p = p < m_Last ? p : m_Last;
    return p;
  }

  /** Interpolated step opacity at a table position. */
  float
  AlphaStepAt(float position, unsigned int & index, float & fraction) const
  {
    IndexAt(position, index, fraction);
    return AlphaStepAtIndex(index, fraction);
  }

  /** The entry at or below a table position (at most the last but one) and the fraction of
   * the position beyond it. */
  void
  IndexAt(float position, unsigned int & index, float & fraction) const
  {
    unsigned int i = static_cast<unsigned int>(position);
    const unsigned int last = static_cast<unsigned int>(m_Alpha.size() - 2);
    i = i > last ? last : i;
    index = i;
    fraction = position - static_cast<float>(i);
  }

  /** The step opacity at entry `index` plus `fraction` (AlphaStepAt's). */
  float
  AlphaStepAtIndex(unsigned int index, float fraction) const
  {
    return m_Alpha[index] + fraction * (m_Alpha[index + 1] - m_Alpha[index]);
  }

  /** Whether PositionsOf serves this table: its positions are computed in float (Build). */
  bool
  HasFloatPositions() const
  {
    return m_FloatPosition;
  }

  /** Position, then IndexAt, of four values at once, with the same
   * operations lane by lane; `finite` gets bit l where value l is finite. Only where
   * HasFloatPositions(). */
  void
  PositionsOf(const float values[4], int32_t index[4], float fraction[4], unsigned int & finite) const
  {
    const __m128 v = _mm_loadu_ps(values);
    const __m128 magnitude = _mm_andnot_ps(_mm_set1_ps(-0.0f), v);
    finite = static_cast<unsigned int>(
      _mm_movemask_ps(_mm_cmplt_ps(magnitude, _mm_set1_ps(std::numeric_limits<float>::infinity()))));
    // MAXPS and MINPS select as Position's p > 0 ? p : 0 and p < last ? p : last (NaN gives 0).
    __m128 p = _mm_mul_ps(_mm_sub_ps(v, _mm_set1_ps(m_LowerF)), _mm_set1_ps(m_ScaleF));
    p = _mm_min_ps(_mm_max_ps(p, _mm_setzero_ps()), _mm_set1_ps(m_Last));
    // For p >= 0, truncating min(p, entries - 2) is truncating p and clamping to entries - 2.
    const __m128i i = _mm_cvttps_epi32(_mm_min_ps(p, _mm_set1_ps(m_LastIndexF)));
    _mm_storeu_si128(reinterpret_cast<__m128i *>(index), i);
    _mm_storeu_ps(fraction, _mm_sub_ps(p, _mm_cvtepi32_ps(i)));
  }

  /** Interpolated step opacity and unshaded colour in one lookup of 8 adjacent floats: the
   * inner loop of unshaded volumes (the dependent) needs nothing else. */
  void
  UnshadedAt(float position, float out[4]) const
  {
    unsigned int i;
    float f;
    IndexAt(position, i, f);
    UnshadedAtIndex(i, f, out);
  }

  /** UnshadedAt at entry `index` plus `fraction`, as one vector (step opacity, r, g, b). */
  __m128
  UnshadedAtIndex(unsigned int index, float fraction) const
  {
    const float * a = &m_Unshaded[4 * index];
    return Blend4(a, a + 4, fraction);
  }

  /** UnshadedAt at entry `index` plus `fraction`, written to out (step opacity, r, g, b). */
  void
  UnshadedAtIndex(unsigned int index, float fraction, float out[4]) const
  {
    _mm_storeu_ps(out, UnshadedAtIndex(index, fraction));
  }

  /** Floats `first` .. `first` + 3 of the interpolated entry at index + fraction (EntryAt's
   * lanes, without the others): the Phong colours read from the table, with no entry in between. */
  __m128
  EntryFloatsAt(unsigned int index, float fraction, unsigned int first) const
  {
    return Blend4(reinterpret_cast<const float *>(&m_Entries[index]) + first,
                  reinterpret_cast<const float *>(&m_Entries[index + 1]) + first, fraction);
  }

  /** The interpolated entry's specular exponent (EntryAt's). */
  float
  ExponentAt(unsigned int index, float fraction) const
  {
    const float a = m_Entries[index].Exponent, b = m_Entries[index + 1].Exponent;
    return a + fraction * (b - a);
  }

  /** Whether Specular reads its table (one exponent for the whole function) and ignores the
   * exponent it is given. */
  bool
  HasSpecularTable() const
  {
    return !m_SpecularTable.empty();
  }

  /** Interpolated entry (all fields) at index + fraction. */
  void
  EntryAt(unsigned int index, float fraction, Entry & out) const
  {
    const float * a = reinterpret_cast<const float *>(&m_Entries[index]);
    const float * b = reinterpret_cast<const float *>(&m_Entries[index + 1]);
    float * o = reinterpret_cast<float *>(&out);
    static_assert(sizeof(Entry) == 16 * sizeof(float), "four lanes of four");
    for (unsigned int k = 0; k < 16; k += 4)
    {
      _mm_storeu_ps(o + k, Blend4(a + k, b + k, fraction));
    }
  }

  /** The lowest value the table covers, in the volume's units. */
  double
  GetLower() const
  {
    return m_Lower;
  }
  /** The highest value the table covers, in the volume's units. */
  double
  GetUpper() const
  {
    return m_Upper;
  }
  /** Whether every entry's unshaded colour is finite, and so small (below 1e30) that every blend
   * of two entries is finite too: then compositing a sample of opacity 0 changes no bit
   * ((1 - A) * 0 * c is 0, and x + 0 is x), and the renderer need not branch on the opacity. */
  bool
  HasFiniteColors() const
  {
    return m_FiniteColors;
  }

  /** False when the function is transparent everywhere: the renderer then skips the volume. */
  bool
  IsAnywhereOpaque() const
  {
    return m_AnyOpaque;
  }
  /** Whether every value in [lower, upper] has an opacity above kOpacityFloorPerMm before
   * Build's floor (the entries a lookup there blends). */
  bool
  IsPositiveOver(double lower, double upper) const
  {
    if (m_UnflooredZeros.empty() || !(lower <= upper))
    {
      return false;
    }
    const double a = std::max(0.0, std::min((lower - m_Lower) * m_Scale, static_cast<double>(m_Last)));
    const double b = std::max(0.0, std::min((upper - m_Lower) * m_Scale, static_cast<double>(m_Last)));
    const std::size_t i = static_cast<std::size_t>(std::floor(a));
    const std::size_t j = static_cast<std::size_t>(std::ceil(b));
    return m_UnflooredZeros[j + 1] - m_UnflooredZeros[i] == 0;
  }
  /** Whether Build's floor set some entry that was visible to 0. */
  bool
  IsFloored() const
  {
    return m_Floored;
  }
  /** The number of entries after Build. */
  std::size_t
  GetNumberOfEntries() const
  {
    return m_Entries.size();
  }

private:
  /** a[l] + f (b[l] - a[l]) for the four floats from a and b: the scalar blend lane by lane, so
   * the same bits. */
  static __m128
  Blend4(const float * a, const float * b, float f)
  {
    const __m128 lo = _mm_loadu_ps(a);
    const __m128 hi = _mm_loadu_ps(b);
    return _mm_add_ps(lo, _mm_mul_ps(_mm_set1_ps(f), _mm_sub_ps(hi, lo)));
  }

  std::vector<Entry> m_Entries;
  std::vector<float> m_Alpha;
  std::vector<float> m_Unshaded; // alpha step, r, g, b per entry
  static constexpr unsigned int kSpecularEntries = 1024;
  std::vector<float> m_SpecularTable;
  double m_Lower{ 0.0 };
  double m_Upper{ 1.0 };
  double m_Scale{ 1.0 };
  float m_LowerF{ 0.0f };
  float m_ScaleF{ 1.0f };
  bool m_FloatPosition{ false };
  float m_Last{ 1.0f };
  float m_LastIndexF{ 0.0f }; // entries - 2, the last index AlphaStepAt interpolates from
  bool m_AnyOpaque{ false };
  std::vector<uint32_t> m_UnflooredZeros; // prefix counts of entries 0 before the floor
  bool m_Floored{ false };
  bool m_FiniteColors{ true };
};

} // namespace depvr

#endif
