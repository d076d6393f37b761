// libFuzzer target: building transfer functions from fuzzed point lists and parameters, and
// tabulating them as the renderer does (ClassificationTable), then looking values up.
#include "depvrClassificationTable.h"
#include "depvrMaterialTransferFunction.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrSigmoidTransferFunction.h"
#include <cmath>
#include <cstring>
#include <stdexcept>

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t * data, size_t size)
{
  if (size < 8 * 6)
    return 0;
  double d[6];
  std::memcpy(d, data, sizeof d);
  const std::string text(reinterpret_cast<const char *>(data + sizeof d), size - sizeof d);
  const auto bar = text.find('|');
  const std::string opacityText = text.substr(0, bar);
  const std::string colorText = bar == std::string::npos ? std::string("0:0:0:0") : text.substr(bar + 1);
  depvr::PhongParameters phong;
  const double step = std::isfinite(d[0]) && d[0] > 1e-4 && d[0] < 1e6 ? d[0] : 0.5;
  auto check = [&](const depvr::TransferFunction & f) {
    depvr::ClassificationTable table;
    table.Build(f, phong, step, 64);
    for (int k = 1; k < 6; ++k)
    {
      const float v = static_cast<float>(d[k]);
      const float p = table.Position(v);
      unsigned int index;
      float fraction;
      const float a = table.AlphaStepAt(p, index, fraction);
      depvr::ClassificationTable::Entry e;
      table.EntryAt(index, fraction, e);
      if (std::isfinite(v) && !(a >= 0.0f && a <= 1.0f))
        __builtin_trap();
    }
  };
  try
  {
    auto f = depvr::PiecewiseLinearTransferFunction::New();
    f->SetOpacityPoints(depvr::ParseOpacityPoints(opacityText));
    f->SetColorPoints(depvr::ParseColorPoints(colorText));
    check(*f);
  }
  catch (const std::invalid_argument &)
  {
  }
  catch (const itk::ExceptionObject &)
  {
  }
  try
  {
    auto s = depvr::SigmoidTransferFunction::New();
    s->SetOffset(d[1]);
    s->SetSlope(d[2]);
    s->SetMaximumOpacity(std::isfinite(d[3]) ? std::fmod(std::abs(d[3]), 1.0) : 0.3);
    s->SetColorPoints({ { 0.0, { { 0, 0, 0 } } }, { 1.0, { { 1, 1, 1 } } } });
    check(*s);
  }
  catch (const itk::ExceptionObject &)
  {
  }
  try
  {
    auto m = depvr::MaterialTransferFunction::New();
    depvr::MaterialTransferFunction::Material a;
    a.Center = d[1];
    a.Width = d[2];
    a.Opacity = d[3];
    m->AddMaterial(a);
    a.Center = d[4];
    a.Width = d[5];
    m->AddMaterial(a);
    check(*m);
  }
  catch (const itk::ExceptionObject &)
  {
  }
  return 0;
}
