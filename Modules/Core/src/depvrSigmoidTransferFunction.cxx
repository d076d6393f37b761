#include "depvrSigmoidTransferFunction.h"

#include <algorithm>
#include <cmath>

namespace depvr
{
namespace
{
// tanh(kSigmoidSaturation) differs from 1 by 2e-7: beyond offset +- that many 1/slope the
// function is constant to float precision, so the table need not extend further.
constexpr double kSigmoidSaturation = 8.0;
} // namespace

SigmoidTransferFunction::SigmoidTransferFunction()
  : m_Color(PiecewiseLinearTransferFunction::New())
{}

void
SigmoidTransferFunction::SetColorPoints(std::vector<PiecewiseLinearTransferFunction::ColorPoint> points)
{
  m_Color->SetColorPoints(std::move(points));
  this->Modified();
}

double
SigmoidTransferFunction::EvaluateOpacity(double value) const
{
  const double f = m_MaximumOpacity * 0.5 * (1.0 + std::tanh(m_Slope * (value - m_Offset)));
  if (!(m_LowerCutoff > -HUGE_VAL))
  {
    return f; // no cutoff: the thesis' function as it is
  }
  if (value <= m_LowerCutoff)
  {
    return 0.0;
  }
  const double atCutoff = m_MaximumOpacity * 0.5 * (1.0 + std::tanh(m_Slope * (m_LowerCutoff - m_Offset)));
  const double rest = m_MaximumOpacity - atCutoff;
  return rest > 0.0 ? std::max(0.0, m_MaximumOpacity * (f - atCutoff) / rest) : 0.0;
}

Classification
SigmoidTransferFunction::Evaluate(double value, const PhongParameters & phong) const
{
  Classification c = m_Color->Evaluate(value, phong);
  c.Opacity = this->EvaluateOpacity(value);
  return c;
}

void
SigmoidTransferFunction::GetValueRange(double & lower, double & upper) const
{
  m_Color->GetValueRange(lower, upper);
  const bool hasColor = !m_Color->GetColorPoints().empty();
  if (m_Slope != 0.0 && std::isfinite(m_Slope))
  {
    const double half = kSigmoidSaturation / std::abs(m_Slope);
    const double lo = m_Offset - half;
    const double hi = m_Offset + half;
    lower = hasColor ? std::min(lower, lo) : lo;
    upper = hasColor ? std::max(upper, hi) : hi;
  }
  if (std::isfinite(m_LowerCutoff))
  {
    // The table must reach the cutoff, so that values below its range read the 0 there.
    lower = std::min(lower, m_LowerCutoff);
    upper = std::max(upper, m_LowerCutoff);
  }
}

std::vector<double>
SigmoidTransferFunction::GetBreakpoints() const
{
  return std::isfinite(m_LowerCutoff) ? std::vector<double>{ m_LowerCutoff } : std::vector<double>{};
}

void
SigmoidTransferFunction::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MaximumOpacity: " << m_MaximumOpacity << '\n'
     << indent << "Slope: " << m_Slope << '\n'
     << indent << "Offset: " << m_Offset << '\n'
     << indent << "LowerCutoff: " << m_LowerCutoff << '\n';
}

} // namespace depvr
