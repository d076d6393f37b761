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
  return m_MaximumOpacity * 0.5 * (1.0 + std::tanh(m_Slope * (value - m_Offset)));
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
}

void
SigmoidTransferFunction::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MaximumOpacity: " << m_MaximumOpacity << '\n'
     << indent << "Slope: " << m_Slope << '\n'
     << indent << "Offset: " << m_Offset << '\n';
}

} // namespace depvr
