#include "depvrPiecewiseLinearTransferFunction.h"

#include "itkMacro.h"
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace depvr
{
namespace
{
bool
InUnitInterval(double x)
{
  return std::isfinite(x) && x >= 0.0 && x <= 1.0;
}

std::vector<std::string>
Split(const std::string & text, char separator)
{
  std::vector<std::string> parts;
  std::string current;
  std::istringstream stream(text);
  while (std::getline(stream, current, separator))
  {
    parts.push_back(current);
  }
  if (!text.empty() && text.back() == separator)
  {
    parts.emplace_back();
  }
  return parts;
}

double
ParseNumber(const std::string & item, const std::string & field)
{
  std::size_t used = 0;
  double value = 0.0;
  try
  {
    value = std::stod(field, &used);
  }
  catch (const std::exception &)
  {
    used = 0;
  }
  if (used == 0 || used != field.size() || !std::isfinite(value))
  {
    throw std::invalid_argument("'" + item + "': '" + field + "' is not a finite number");
  }
  return value;
}

std::vector<std::vector<double>>
ParseItems(const std::string & text, std::size_t fields, const char * form)
{
  if (text.find_first_not_of(" \t") == std::string::npos)
  {
    throw std::invalid_argument(std::string("empty list, expected ") + form);
  }
  std::vector<std::vector<double>> items;
  for (const std::string & item : Split(text, ','))
  {
    const std::vector<std::string> parts = Split(item, ':');
    if (parts.size() != fields)
    {
      throw std::invalid_argument("'" + item + "' is not of the form " + form);
    }
    std::vector<double> values;
    for (const std::string & p : parts)
    {
      values.push_back(ParseNumber(item, p));
    }
    items.push_back(values);
  }
  return items;
}

template <typename TPoint, typename TGet>
double
Interpolate(const std::vector<TPoint> & points, double value, TGet get)
{
  if (!(value > points.front().Value)) // NaN too: upper_bound would return end()
  {
    return get(points.front());
  }
  if (value >= points.back().Value)
  {
    return get(points.back());
  }
  const auto upper = std::upper_bound(points.begin(), points.end(), value,
                                      [](double v, const TPoint & p) { return v < p.Value; });
  const TPoint & b = *upper;
  const TPoint & a = *(upper - 1);
  const double width = b.Value - a.Value;
  if (!(width > 0.0))
  {
    return get(b);
  }
  const double f = (value - a.Value) / width;
  return get(a) + f * (get(b) - get(a));
}
} // namespace

void
PiecewiseLinearTransferFunction::SetOpacityPoints(std::vector<OpacityPoint> points)
{
  for (const OpacityPoint & p : points)
  {
    if (!std::isfinite(p.Value) || !InUnitInterval(p.Opacity))
    {
      itkExceptionMacro("opacity point " << p.Value << ":" << p.Opacity
                                         << " needs a finite value and an opacity in [0,1]");
    }
  }
  std::stable_sort(points.begin(), points.end(),
                   [](const OpacityPoint & a, const OpacityPoint & b) { return a.Value < b.Value; });
  m_OpacityPoints = std::move(points);
  this->Modified();
}

void
PiecewiseLinearTransferFunction::SetColorPoints(std::vector<ColorPoint> points)
{
  for (const ColorPoint & p : points)
  {
    if (!std::isfinite(p.Value) || !InUnitInterval(p.Color[0]) || !InUnitInterval(p.Color[1]) ||
        !InUnitInterval(p.Color[2]))
    {
      itkExceptionMacro("colour point at " << p.Value << " needs a finite value and components in [0,1]");
    }
  }
  std::stable_sort(points.begin(), points.end(),
                   [](const ColorPoint & a, const ColorPoint & b) { return a.Value < b.Value; });
  m_ColorPoints = std::move(points);
  this->Modified();
}

double
PiecewiseLinearTransferFunction::EvaluateOpacity(double value) const
{
  if (m_OpacityPoints.empty())
  {
    return 0.0;
  }
  return Interpolate(m_OpacityPoints, value, [](const OpacityPoint & p) { return p.Opacity; });
}

std::array<double, 3>
PiecewiseLinearTransferFunction::EvaluateColor(double value) const
{
  if (m_ColorPoints.empty())
  {
    return { { 1.0, 1.0, 1.0 } };
  }
  std::array<double, 3> c{};
  for (int k = 0; k < 3; ++k)
  {
    c[k] = Interpolate(m_ColorPoints, value, [k](const ColorPoint & p) { return p.Color[k]; });
  }
  return c;
}

Classification
PiecewiseLinearTransferFunction::Evaluate(double value, const PhongParameters & phong) const
{
  Classification c;
  c.Opacity = this->EvaluateOpacity(value);
  c.Color = this->EvaluateColor(value);
  for (int k = 0; k < 3; ++k)
  {
    c.Ambient[k] = phong.Ambient * c.Color[k];
    c.Diffuse[k] = phong.Diffuse * c.Color[k];
    c.Specular[k] = phong.Specular;
  }
  c.Exponent = phong.Exponent;
  return c;
}

void
PiecewiseLinearTransferFunction::GetValueRange(double & lower, double & upper) const
{
  bool any = false;
  lower = 0.0;
  upper = 1.0;
  auto extend = [&](double v) {
    if (!any)
    {
      lower = upper = v;
      any = true;
    }
    lower = std::min(lower, v);
    upper = std::max(upper, v);
  };
  for (const OpacityPoint & p : m_OpacityPoints)
  {
    extend(p.Value);
  }
  for (const ColorPoint & p : m_ColorPoints)
  {
    extend(p.Value);
  }
}

std::vector<double>
PiecewiseLinearTransferFunction::GetBreakpoints() const
{
  std::vector<double> values;
  for (const OpacityPoint & p : m_OpacityPoints)
  {
    values.push_back(p.Value);
  }
  return values;
}

void
PiecewiseLinearTransferFunction::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "OpacityPoints:";
  for (const OpacityPoint & p : m_OpacityPoints)
  {
    os << ' ' << p.Value << ':' << p.Opacity;
  }
  os << '\n' << indent << "ColorPoints:";
  for (const ColorPoint & p : m_ColorPoints)
  {
    os << ' ' << p.Value << ':' << p.Color[0] << ':' << p.Color[1] << ':' << p.Color[2];
  }
  os << '\n';
}

std::vector<PiecewiseLinearTransferFunction::OpacityPoint>
ParseOpacityPoints(const std::string & text)
{
  std::vector<PiecewiseLinearTransferFunction::OpacityPoint> points;
  for (const std::vector<double> & v : ParseItems(text, 2, "v:a"))
  {
    if (!InUnitInterval(v[1]))
    {
      std::ostringstream msg;
      msg << "opacity " << v[1] << " at value " << v[0] << " is outside [0,1]";
      throw std::invalid_argument(msg.str());
    }
    points.push_back({ v[0], v[1] });
  }
  return points;
}

std::vector<PiecewiseLinearTransferFunction::ColorPoint>
ParseColorPoints(const std::string & text)
{
  std::vector<PiecewiseLinearTransferFunction::ColorPoint> points;
  for (const std::vector<double> & v : ParseItems(text, 4, "v:r:g:b"))
  {
    for (int k = 1; k < 4; ++k)
    {
      if (!InUnitInterval(v[k]))
      {
        std::ostringstream msg;
        msg << "colour component " << v[k] << " at value " << v[0] << " is outside [0,1]";
        throw std::invalid_argument(msg.str());
      }
    }
    points.push_back({ v[0], { { v[1], v[2], v[3] } } });
  }
  return points;
}

} // namespace depvr
