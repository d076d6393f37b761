#include "depvrMaterialTransferFunction.h"

#include "itkMacro.h"
#include <algorithm>
#include <cmath>

namespace depvr
{
void
MaterialTransferFunction::AddMaterial(const Material & m)
{
  auto unit = [](double x) { return std::isfinite(x) && x >= 0.0 && x <= 1.0; };
  bool ok = std::isfinite(m.Center) && std::isfinite(m.Width) && m.Width > 0.0 && unit(m.Opacity) &&
            std::isfinite(m.SpecularExponent) && m.SpecularExponent >= 0.0;
  for (int k = 0; k < 3; ++k)
  {
    ok = ok && unit(m.Ambient[k]) && unit(m.Diffuse[k]) && unit(m.Specular[k]);
  }
  if (!ok)
  {
    itkExceptionMacro("material at centre " << m.Center << " width " << m.Width
                                            << ": needs a positive width, colours and opacity in [0,1]");
  }
  m_Materials.push_back(m);
  this->Modified();
}

void
MaterialTransferFunction::ClearMaterials()
{
  m_Materials.clear();
  this->Modified();
}

std::vector<double>
MaterialTransferFunction::EvaluateWeights(double value) const
{
  std::vector<double> w(m_Materials.size(), 0.0);
  double sum = 0.0;
  for (std::size_t i = 0; i < m_Materials.size(); ++i)
  {
    const Material & m = m_Materials[i];
    w[i] = std::max(0.0, 1.0 - std::abs(m.Center - value) / m.Width);
    sum += w[i];
  }
  if (sum > 1.0)
  {
    for (double & x : w)
    {
      x /= sum;
    }
  }
  return w;
}

Classification
MaterialTransferFunction::Evaluate(double value, const PhongParameters &) const
{
  Classification c;
  const std::vector<double> w = this->EvaluateWeights(value);
  double opacity = 0.0;
  double weightSum = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i)
  {
    const Material & m = m_Materials[i];
    const double a = w[i] * m.Opacity;
    opacity += a;
    // Opacity-weighted average: a transparent material contributes no colour.
    const double cw = a > 0.0 ? a : 0.0;
    weightSum += cw;
    for (int k = 0; k < 3; ++k)
    {
      c.Ambient[k] += cw * m.Ambient[k];
      c.Diffuse[k] += cw * m.Diffuse[k];
      c.Specular[k] += cw * m.Specular[k];
    }
    c.Exponent += cw * m.SpecularExponent;
  }
  c.Opacity = std::min(opacity, 1.0);
  if (weightSum > 0.0)
  {
    for (int k = 0; k < 3; ++k)
    {
      c.Ambient[k] /= weightSum;
      c.Diffuse[k] /= weightSum;
      c.Specular[k] /= weightSum;
      c.Color[k] = std::min(1.0, c.Ambient[k] + c.Diffuse[k]);
    }
    c.Exponent /= weightSum;
  }
  else
  {
    c.Exponent = 1.0;
  }
  return c;
}

void
MaterialTransferFunction::GetValueRange(double & lower, double & upper) const
{
  if (m_Materials.empty())
  {
    lower = 0.0;
    upper = 1.0;
    return;
  }
  lower = m_Materials.front().Center - m_Materials.front().Width;
  upper = m_Materials.front().Center + m_Materials.front().Width;
  for (const Material & m : m_Materials)
  {
    lower = std::min(lower, m.Center - m.Width);
    upper = std::max(upper, m.Center + m.Width);
  }
}

void
MaterialTransferFunction::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Materials: " << m_Materials.size() << '\n';
}

} // namespace depvr
