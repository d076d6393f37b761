// Convergence of the renderer with the step (issue 5): against the double-precision reference
// renderer at a fine step, the error falls monotonically as the step halves; the observed
// order is the log-log slope. On the Marschner-Lobb field (smooth, analytic) and on ch2bet
// (Debian's mricron-data) when installed. Early termination changes a pixel by at most
// 1 - threshold.
#include "depvrStressHelpers.h"
#include "depvrVolumeIO.h"
#include "depvrVolumeStatistics.h"
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sys/stat.h>

using namespace depvr;
using namespace depvr::stress;

namespace
{
const char * kCh2bet = "/usr/share/mricron/templates/ch2bet.nii.gz";

/** Marschner & Lobb (1994), on [-1,1]^3 mapped to a cube of 40 mm sampled at 41^3. */
VolumeType::Pointer
MarschnerLobb()
{
  const double fM = 6.0, alpha = 0.25;
  return MakeVolume({ 41, 41, 41 }, { 1, 1, 1 }, [&](const VolumeType::IndexType &, const VolumeType::PointType & p) {
    const double x = p[0] / 20.0, y = p[1] / 20.0, z = p[2] / 20.0;
    const double r = std::sqrt(x * x + y * y);
    const double rho = std::cos(2 * M_PI * fM * std::cos(M_PI * r / 2));
    return static_cast<float>((1 - std::sin(M_PI * z / 2) + alpha * (1 + rho)) / (2 * (1 + alpha)));
  });
}

/** RMS difference over all pixels and the RGBA channels of both intermediate images. */
double
RmsError(Filter * f, const depvr::testing::ReferenceRenderer & reference, const RenderSetup & s)
{
  double sum = 0;
  for (unsigned j = 0; j < s.Height; ++j)
  {
    for (unsigned i = 0; i < s.Width; ++i)
    {
      const depvr::testing::ReferencePixel p = reference.Render(i, j);
      RGBAImageType::IndexType idx{ { i, j } };
      const auto a = f->GetReferenceOutput()->GetPixel(idx);
      const auto b = f->GetDependentOutput()->GetPixel(idx);
      for (int k = 0; k < 4; ++k)
      {
        sum += (a[k] - p.Reference[k]) * (a[k] - p.Reference[k]) + (b[k] - p.Dependent[k]) * (b[k] - p.Dependent[k]);
      }
    }
  }
  return std::sqrt(sum / (8.0 * s.Width * s.Height));
}

/** Renders at each step, compares with the reference at fineStep, prints the table and
 * checks that the error falls monotonically; returns the mean observed order. */
double
ConvergenceStudy(const std::string & name, const VolumeType * v, const TransferFunction * rtf,
                 const TransferFunction * dtf, RenderSetup s, const std::vector<double> & steps, double fineStep)
{
  auto f0 = Render(v, v, rtf, dtf, s);
  depvr::testing::ReferenceSettings settings;
  settings.Step = fineStep;
  settings.Threshold = s.Threshold;
  settings.Shading = s.Shading;
  const depvr::testing::ReferenceRenderer reference(v, v, rtf, dtf, f0->GetCameraFrame(), settings);
  std::vector<double> errors;
  std::cout << "convergence on " << name << " (" << s.Width << "x" << s.Height << ", reference step " << fineStep
            << " mm, RMS over RGBA of both pictures)\n"
            << "  step mm      RMS error    observed order\n";
  for (double step : steps)
  {
    s.Step = step;
    auto f = Render(v, v, rtf, dtf, s);
    EXPECT_EQ(CheckOutputsFinite(f, s.Threshold, name), 0);
    errors.push_back(RmsError(f, reference, s));
    std::cout << "  " << std::setw(8) << step << "  " << std::setw(12) << std::scientific << std::setprecision(3)
              << errors.back() << std::defaultfloat;
    if (errors.size() > 1)
    {
      const std::size_t n = errors.size();
      std::cout << "    " << std::fixed << std::setprecision(2)
                << std::log(errors[n - 2] / errors[n - 1]) / std::log(steps[n - 2] / steps[n - 1]) << std::defaultfloat;
    }
    std::cout << '\n';
  }
  for (std::size_t i = 1; i < errors.size(); ++i)
  {
    EXPECT_LT(errors[i], errors[i - 1]) << name << ": error must fall as the step goes from " << steps[i - 1]
                                        << " to " << steps[i];
  }
  const double order = std::log(errors.front() / errors.back()) / std::log(steps.front() / steps.back());
  std::cout << "  overall observed order (log-log slope) " << std::setprecision(3) << order << std::endl;
  ::testing::Test::RecordProperty(name + "_order", std::to_string(order));
  return order;
}

/** |pixel(threshold) - pixel(no early termination)| <= 1 - threshold, channel by channel. */
void
ExpectEarlyTerminationBounded(const VolumeType * v, const TransferFunction * rtf, const TransferFunction * dtf,
                              RenderSetup s)
{
  s.Threshold = 1.0;
  auto full = Render(v, v, rtf, dtf, s);
  for (double threshold : { 0.5, 0.9, 0.97, 0.99 })
  {
    s.Threshold = threshold;
    auto early = Render(v, v, rtf, dtf, s);
    double worst = 0.0;
    const auto n = full->GetReferenceOutput()->GetBufferedRegion().GetNumberOfPixels();
    for (std::size_t i = 0; i < n; ++i)
    {
      for (int k = 0; k < 4; ++k)
      {
        worst = std::max(worst, static_cast<double>(std::abs(full->GetReferenceOutput()->GetBufferPointer()[i][k] -
                                                             early->GetReferenceOutput()->GetBufferPointer()[i][k])));
      }
    }
    std::cout << "  early termination at " << threshold << ": largest change " << worst << " (bound "
              << 1 - threshold << ")" << std::endl;
    EXPECT_LE(worst, 1.0 - threshold + 1e-6);
  }
}
} // namespace

TEST(Convergence, MarschnerLobbErrorFallsMonotonicallyWithTheStep)
{
  auto v = MarschnerLobb();
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.08, 0.2, 1.0);
  auto dtf = Ramp(0.5, 0.0, 0.9, 0.05, 0.0, 1.0);
  RenderSetup s;
  s.Width = s.Height = 24;
  s.Azimuth = 30;
  s.Elevation = 20;
  s.Threshold = 1.0; // no early termination: the quadrature alone
  const double order = ConvergenceStudy("Marschner-Lobb", v, rtf, dtf, s, { 2.0, 1.0, 0.5, 0.25, 0.125 }, 1.0 / 64);
  EXPECT_GT(order, 0.8); // at least first order
  ExpectEarlyTerminationBounded(v, rtf, dtf, s);
}

TEST(Convergence, Ch2betErrorFallsMonotonicallyWithTheStep)
{
  struct stat st;
  if (::stat(kCh2bet, &st) != 0)
  {
    GTEST_SKIP() << kCh2bet << " not installed (Debian package mricron-data)";
  }
  auto v = ReadVolume(kCh2bet);
  const auto p = NonZeroPercentiles(v, { 10.0, 50.0, 99.0 });
  auto rtf = Ramp(p[0], 0.0, p[1], 0.05, 0.3, 1.0);
  auto dtf = Ramp(p[1], 0.0, p[2], 0.02, 0.0, 1.0);
  RenderSetup s;
  s.Width = s.Height = 32;
  s.Azimuth = 30;
  s.Elevation = 20;
  s.Threshold = 1.0;
  const double order = ConvergenceStudy("ch2bet", v, rtf, dtf, s, { 2.0, 1.0, 0.5, 0.25 }, 1.0 / 32);
  EXPECT_GT(order, 0.8);
  ExpectEarlyTerminationBounded(v, rtf, dtf, s);
}
