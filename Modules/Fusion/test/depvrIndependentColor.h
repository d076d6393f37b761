#ifndef depvrIndependentColor_h
#define depvrIndependentColor_h

// An implementation of sRGB -> CIELAB, CIEDE2000, the Machado et al. (2009) simulation and the
// colour-map figures that shares no code with the library (depvrColorScience, depvrColorMapMetrics):
// published constants instead of derived ones, radians instead of degrees, two-pass statistics.
// The tests check it against Sharma et al.'s 34 pairs, then hold the library's map and its
// metrics against it.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

namespace depvr
{
namespace colortest
{
using Triple = std::array<double, 3>;

constexpr double kTwoPi = 6.283185307179586;

/** sRGB-encoded value in [0,1] -> linear (IEC 61966-2-1). */
inline double
Linearize(double v)
{
  return v > 0.04045 ? std::pow((v + 0.055) / 1.055, 2.4) : v / 12.92;
}

/** Linear sRGB -> CIELAB with Lindbloom's published sRGB (D65) matrix and white, and the CIE's
 * epsilon/kappa form of f. */
inline Triple
LinearToLab(const Triple & c)
{
  const double X = 0.4124564 * c[0] + 0.3575761 * c[1] + 0.1804375 * c[2];
  const double Y = 0.2126729 * c[0] + 0.7151522 * c[1] + 0.0721750 * c[2];
  const double Z = 0.0193339 * c[0] + 0.1191920 * c[1] + 0.9503041 * c[2];
  constexpr double epsilon = 216.0 / 24389.0, kappa = 24389.0 / 27.0;
  auto f = [&](double t) { return t > epsilon ? std::cbrt(t) : (kappa * t + 16.0) / 116.0; };
  const double fx = f(X / 0.95047), fy = f(Y / 1.00000), fz = f(Z / 1.08883);
  return { { 116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz) } };
}

inline Triple
EncodedToLab(const Triple & v)
{
  return LinearToLab({ { Linearize(v[0]), Linearize(v[1]), Linearize(v[2]) } });
}

/** CIEDE2000 with kL = kC = kH = 1, angles in radians throughout. */
inline double
DeltaE2000(const Triple & x, const Triple & y)
{
  const double cStar = 0.5 * (std::sqrt(x[1] * x[1] + x[2] * x[2]) + std::sqrt(y[1] * y[1] + y[2] * y[2]));
  const double c7 = std::pow(cStar, 7);
  const double g = 0.5 * (1.0 - std::sqrt(c7 / (c7 + std::pow(25.0, 7))));
  struct Prime
  {
    double L, C, h; // h in [0, 2 pi)
  };
  auto prime = [&](const Triple & c)
  {
    const double a = c[1] * (1.0 + g);
    double h = (a == 0.0 && c[2] == 0.0) ? 0.0 : std::atan2(c[2], a);
    if (h < 0.0)
      h += kTwoPi;
    return Prime{ c[0], std::sqrt(a * a + c[2] * c[2]), h };
  };
  const Prime p = prime(x), q = prime(y);
  const double pi = kTwoPi / 2.0;
  const bool neutral = p.C * q.C == 0.0;
  double dh = q.h - p.h;
  if (neutral)
    dh = 0.0;
  else if (dh > pi)
    dh -= kTwoPi;
  else if (dh < -pi)
    dh += kTwoPi;
  double hMean = p.h + q.h;
  if (!neutral)
  {
    if (std::fabs(p.h - q.h) > pi)
      hMean += hMean < kTwoPi ? kTwoPi : -kTwoPi;
    hMean *= 0.5;
  }
  const double lMean = 0.5 * (p.L + q.L), cMean = 0.5 * (p.C + q.C);
  const double deg = pi / 180.0;
  const double t = 1.0 - 0.17 * std::cos(hMean - 30.0 * deg) + 0.24 * std::cos(2.0 * hMean) +
                   0.32 * std::cos(3.0 * hMean + 6.0 * deg) - 0.20 * std::cos(4.0 * hMean - 63.0 * deg);
  const double u = (hMean / deg - 275.0) / 25.0;
  const double rotation = 60.0 * deg * std::exp(-u * u); // 2 dTheta
  const double cm7 = std::pow(cMean, 7);
  const double rT = -2.0 * std::sqrt(cm7 / (cm7 + std::pow(25.0, 7))) * std::sin(rotation);
  const double l50 = (lMean - 50.0) * (lMean - 50.0);
  const double dL = (q.L - p.L) / (1.0 + 0.015 * l50 / std::sqrt(20.0 + l50));
  const double dC = (q.C - p.C) / (1.0 + 0.045 * cMean);
  const double dH = 2.0 * std::sqrt(p.C * q.C) * std::sin(0.5 * dh) / (1.0 + 0.015 * cMean * t);
  return std::sqrt(dL * dL + dC * dC + dH * dH + rT * dC * dH);
}

/** Machado, Oliveira and Fernandes (2009), severity 1, on linear RGB, clamped. */
inline Triple
Dichromat(const Triple & encoded, bool protanope)
{
  static const double protanopia[3][3] = { { 0.152286, 1.052583, -0.204868 },
                                           { 0.114503, 0.786281, 0.099216 },
                                           { -0.003882, -0.048116, 1.051998 } };
  static const double deuteranopia[3][3] = { { 0.367322, 0.860646, -0.227968 },
                                             { 0.280085, 0.672501, 0.047413 },
                                             { -0.011820, 0.042940, 0.968881 } };
  const auto & m = protanope ? protanopia : deuteranopia;
  const Triple l{ { Linearize(encoded[0]), Linearize(encoded[1]), Linearize(encoded[2]) } };
  Triple out;
  for (int i = 0; i < 3; ++i)
    out[i] = std::min(1.0, std::max(0.0, m[i][0] * l[0] + m[i][1] * l[1] + m[i][2] * l[2]));
  return out;
}

/** A component rounded to 8 bits as a picture stores it, on [0,1]. */
inline double
EightBit(double v)
{
  return std::floor(std::min(1.0, std::max(0.0, v)) * 255.0 + 0.5) / 255.0;
}

inline double
CoefficientOfVariation(const std::vector<double> & x)
{
  double mean = 0.0;
  for (double v : x)
    mean += v;
  mean /= static_cast<double>(x.size());
  double variance = 0.0;
  for (double v : x)
    variance += (v - mean) * (v - mean);
  variance /= static_cast<double>(x.size());
  return std::sqrt(variance) / mean;
}

/** The figures on the 101 x 101 grid of (r, d), computed from scratch. */
struct Figures
{
  double LightnessLeak{ 0 }, DependentCV{ 0 }, ReferenceCV{ 0 }, Clip{ 0 };
  double DeuteranopeEndpoints{ HUGE_VAL }, ProtanopeEndpoints{ HUGE_VAL };
};

inline Figures
Measure(const std::function<Triple(double, double)> & map)
{
  constexpr int n = 101, step = 10;
  std::vector<Triple> encoded(n * n), lab(n * n);
  Figures f;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
    {
      const Triple c = map(i / 100.0, j / 100.0);
      for (double v : c)
        f.Clip = std::max(f.Clip, std::max(v - 1.0, -v));
      encoded[i * n + j] = { { EightBit(c[0]), EightBit(c[1]), EightBit(c[2]) } };
      lab[i * n + j] = EncodedToLab(encoded[i * n + j]);
    }
  for (int i = 0; i < n; ++i)
  {
    double lo = 1e9, hi = -1e9;
    for (int j = 0; j < n; ++j)
      lo = std::min(lo, lab[i * n + j][0]), hi = std::max(hi, lab[i * n + j][0]);
    f.LightnessLeak = std::max(f.LightnessLeak, hi - lo);
    if (i < 20)
      continue; // r in [0.2, 1]
    std::vector<double> steps;
    for (int j = 0; j + step < n; ++j)
      steps.push_back(DeltaE2000(lab[i * n + j], lab[i * n + j + step]));
    f.DependentCV = std::max(f.DependentCV, CoefficientOfVariation(steps));
    for (const bool protanope : { false, true })
    {
      const double de = DeltaE2000(LinearToLab(Dichromat(encoded[i * n], protanope)),
                                   LinearToLab(Dichromat(encoded[i * n + n - 1], protanope)));
      double & worst = protanope ? f.ProtanopeEndpoints : f.DeuteranopeEndpoints;
      worst = std::min(worst, de);
    }
  }
  for (int j = 0; j < n; ++j)
  {
    std::vector<double> steps;
    for (int i = 0; i + step < n; ++i)
      steps.push_back(DeltaE2000(lab[i * n + j], lab[(i + step) * n + j]));
    f.ReferenceCV = std::max(f.ReferenceCV, CoefficientOfVariation(steps));
  }
  return f;
}
} // namespace colortest
} // namespace depvr

#endif
