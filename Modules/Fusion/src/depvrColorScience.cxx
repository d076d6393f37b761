#include "depvrColorScience.h"

#include <algorithm>
#include <cmath>
#include <ostream>

namespace depvr
{
namespace
{
using MatrixType = std::array<std::array<double, 3>, 3>;

constexpr double kPi = 3.14159265358979323846;

MatrixType
Inverse(const MatrixType & m)
{
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  MatrixType inv;
  inv[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det;
  inv[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
  inv[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
  inv[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det;
  inv[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
  inv[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
  inv[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det;
  inv[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
  inv[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
  return inv;
}

std::array<double, 3>
Apply(const MatrixType & m, const std::array<double, 3> & v)
{
  return { { m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
             m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
             m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2] } };
}

/** Linear sRGB -> XYZ from the Rec. 709 primaries and the D65 white (chromaticities of IEC
 * 61966-2-1), derived rather than copied so that white maps to a* = b* = 0 exactly: the columns are
 * the primaries' XYZ scaled so that they sum to the white's XYZ (Y = 1). */
struct SRGBSpace
{
  MatrixType ToXYZ{};
  MatrixType FromXYZ{};
  std::array<double, 3> White{};

  SRGBSpace()
  {
    const double x[3] = { 0.64, 0.30, 0.15 }, y[3] = { 0.33, 0.60, 0.06 };
    const double wx = 0.3127, wy = 0.3290;
    White = { { wx / wy, 1.0, (1.0 - wx - wy) / wy } };
    MatrixType primaries;
    for (int c = 0; c < 3; ++c)
    {
      primaries[0][c] = x[c] / y[c];
      primaries[1][c] = 1.0;
      primaries[2][c] = (1.0 - x[c] - y[c]) / y[c];
    }
    const auto scale = Apply(Inverse(primaries), White);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        ToXYZ[r][c] = primaries[r][c] * scale[c];
    FromXYZ = Inverse(ToXYZ);
  }
};

const SRGBSpace &
Space()
{
  static const SRGBSpace space;
  return space;
}

// CIELAB's f and its inverse (CIE 15:2004): cube root above (6/29)^3, a line below.
constexpr double kDelta = 6.0 / 29.0;

double
LabF(double t)
{
  return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3.0 * kDelta * kDelta) + 4.0 / 29.0;
}

double
LabFInverse(double f)
{
  return f > kDelta ? f * f * f : 3.0 * kDelta * kDelta * (f - 4.0 / 29.0);
}

double
Radians(double degrees)
{
  return degrees * kPi / 180.0;
}

double
Degrees(double radians)
{
  return radians * 180.0 / kPi;
}

/** The hue angle of (a, b) in degrees, [0, 360); 0 for the neutral axis (Sharma et al., eq. 4). */
double
HueAngle(double a, double b)
{
  if (a == 0.0 && b == 0.0)
    return 0.0;
  const double h = Degrees(std::atan2(b, a));
  return h < 0.0 ? h + 360.0 : h;
}
} // namespace

double
SRGBEncode(double linear)
{
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

double
SRGBDecode(double encoded)
{
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

LabColorType
LinearRGBToLab(const RGBColorType & linear)
{
  const SRGBSpace & space = Space();
  const auto xyz = Apply(space.ToXYZ, linear);
  const double fx = LabF(xyz[0] / space.White[0]);
  const double fy = LabF(xyz[1] / space.White[1]);
  const double fz = LabF(xyz[2] / space.White[2]);
  return { { 116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz) } };
}

RGBColorType
LabToLinearRGB(const LabColorType & lab)
{
  const SRGBSpace & space = Space();
  const double fy = (lab[0] + 16.0) / 116.0;
  const double fx = fy + lab[1] / 500.0;
  const double fz = fy - lab[2] / 200.0;
  const std::array<double, 3> xyz{ { space.White[0] * LabFInverse(fx), space.White[1] * LabFInverse(fy),
                                     space.White[2] * LabFInverse(fz) } };
  return Apply(space.FromXYZ, xyz);
}

double
LightnessToLuminance(double lightness)
{
  return LabFInverse((lightness + 16.0) / 116.0);
}

LabColorType
SRGBToLab(const RGBColorType & encoded)
{
  return LinearRGBToLab({ { SRGBDecode(encoded[0]), SRGBDecode(encoded[1]), SRGBDecode(encoded[2]) } });
}

RGBColorType
LabToSRGB(const LabColorType & lab)
{
  const auto linear = LabToLinearRGB(lab);
  // The transfer function of a component outside [0,1] is extended oddly (negative values) and by
  // the same power above 1, so that an out-of-gamut colour is reported by how far it leaves.
  auto encode = [](double x) { return x < 0.0 ? -SRGBEncode(-x) : SRGBEncode(x); };
  return { { encode(linear[0]), encode(linear[1]), encode(linear[2]) } };
}

double
CIEDE2000(const LabColorType & first, const LabColorType & second)
{
  // Sharma, Wu and Dalal (2005), equations (2)-(22); kL = kC = kH = 1.
  const double L1 = first[0], a1 = first[1], b1 = first[2];
  const double L2 = second[0], a2 = second[1], b2 = second[2];
  const double C1 = std::hypot(a1, b1), C2 = std::hypot(a2, b2);
  const double Cbar = 0.5 * (C1 + C2);
  const double Cbar7 = std::pow(Cbar, 7.0);
  const double twentyFive7 = 6103515625.0; // 25^7
  const double G = 0.5 * (1.0 - std::sqrt(Cbar7 / (Cbar7 + twentyFive7)));
  const double a1p = (1.0 + G) * a1, a2p = (1.0 + G) * a2;
  const double C1p = std::hypot(a1p, b1), C2p = std::hypot(a2p, b2);
  const double h1p = HueAngle(a1p, b1), h2p = HueAngle(a2p, b2);

  const double dLp = L2 - L1;
  const double dCp = C2p - C1p;
  double dhp = 0.0;
  if (C1p * C2p != 0.0)
  {
    dhp = h2p - h1p;
    if (dhp > 180.0)
      dhp -= 360.0;
    else if (dhp < -180.0)
      dhp += 360.0;
  }
  const double dHp = 2.0 * std::sqrt(C1p * C2p) * std::sin(Radians(dhp / 2.0));

  const double Lbarp = 0.5 * (L1 + L2);
  const double Cbarp = 0.5 * (C1p + C2p);
  double hbarp = h1p + h2p;
  if (C1p * C2p != 0.0)
  {
    if (std::abs(h1p - h2p) <= 180.0)
      hbarp = 0.5 * (h1p + h2p);
    else if (h1p + h2p < 360.0)
      hbarp = 0.5 * (h1p + h2p + 360.0);
    else
      hbarp = 0.5 * (h1p + h2p - 360.0);
  }
  const double T = 1.0 - 0.17 * std::cos(Radians(hbarp - 30.0)) + 0.24 * std::cos(Radians(2.0 * hbarp)) +
                   0.32 * std::cos(Radians(3.0 * hbarp + 6.0)) - 0.20 * std::cos(Radians(4.0 * hbarp - 63.0));
  const double dTheta = 30.0 * std::exp(-((hbarp - 275.0) / 25.0) * ((hbarp - 275.0) / 25.0));
  const double Cbarp7 = std::pow(Cbarp, 7.0);
  const double RC = 2.0 * std::sqrt(Cbarp7 / (Cbarp7 + twentyFive7));
  const double Lm50 = (Lbarp - 50.0) * (Lbarp - 50.0);
  const double SL = 1.0 + 0.015 * Lm50 / std::sqrt(20.0 + Lm50);
  const double SC = 1.0 + 0.045 * Cbarp;
  const double SH = 1.0 + 0.015 * Cbarp * T;
  const double RT = -std::sin(Radians(2.0 * dTheta)) * RC;
  const double l = dLp / SL, c = dCp / SC, h = dHp / SH;
  return std::sqrt(std::max(0.0, l * l + c * c + h * h + RT * c * h));
}

double
MaxSRGBChroma(double lightness, double hueDegrees)
{
  if (!(lightness > 0.0 && lightness < 100.0))
    return 0.0;
  const double ca = std::cos(Radians(hueDegrees)), sb = std::sin(Radians(hueDegrees));
  auto inside = [&](double chroma)
  {
    const auto rgb = LabToLinearRGB({ { lightness, chroma * ca, chroma * sb } });
    return rgb[0] >= 0.0 && rgb[0] <= 1.0 && rgb[1] >= 0.0 && rgb[1] <= 1.0 && rgb[2] >= 0.0 && rgb[2] <= 1.0;
  };
  // sRGB's largest chroma is about 134 (blue at L* 32): 200 is outside for every hue.
  double lo = 0.0, hi = 200.0;
  while (hi - lo > 1e-7)
  {
    const double mid = 0.5 * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return lo;
}

std::ostream &
operator<<(std::ostream & os, ColorVisionEnums::Deficiency deficiency)
{
  switch (deficiency)
  {
    case ColorVisionEnums::Deficiency::Protanopia:
      return os << "protanopia";
    case ColorVisionEnums::Deficiency::Deuteranopia:
      return os << "deuteranopia";
    case ColorVisionEnums::Deficiency::Tritanopia:
      return os << "tritanopia";
  }
  return os << "unknown";
}

const std::array<std::array<double, 3>, 3> &
MachadoMatrix(ColorVisionEnums::Deficiency deficiency)
{
  // Machado, Oliveira and Fernandes (2009), precomputed matrices for severity 1.0.
  static const MatrixType protanopia{ { { { 0.152286, 1.052583, -0.204868 } },
                                        { { 0.114503, 0.786281, 0.099216 } },
                                        { { -0.003882, -0.048116, 1.051998 } } } };
  static const MatrixType deuteranopia{ { { { 0.367322, 0.860646, -0.227968 } },
                                          { { 0.280085, 0.672501, 0.047413 } },
                                          { { -0.011820, 0.042940, 0.968881 } } } };
  static const MatrixType tritanopia{ { { { 1.255528, -0.076749, -0.178779 } },
                                        { { -0.078411, 0.930809, 0.147602 } },
                                        { { 0.004733, 0.691367, 0.303900 } } } };
  switch (deficiency)
  {
    case ColorVisionEnums::Deficiency::Protanopia:
      return protanopia;
    case ColorVisionEnums::Deficiency::Deuteranopia:
      return deuteranopia;
    case ColorVisionEnums::Deficiency::Tritanopia:
      break;
  }
  return tritanopia;
}

RGBColorType
SimulateColorVisionDeficiency(const RGBColorType & encoded, ColorVisionEnums::Deficiency deficiency)
{
  const RGBColorType linear{ { SRGBDecode(encoded[0]), SRGBDecode(encoded[1]), SRGBDecode(encoded[2]) } };
  auto simulated = Apply(MachadoMatrix(deficiency), linear);
  for (double & x : simulated)
    x = std::min(1.0, std::max(0.0, x));
  return simulated;
}

} // namespace depvr
