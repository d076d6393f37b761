// depvr render: the parsers of the options that are more than a number (depvrRenderScene.h).
#include "depvrRenderScene.h"

#include "depvrCommandLineParsing.h"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace depvr
{
using Json = nlohmann::json;
/** "X0,X1,Y0,Y1,Z0,Z1" in LPS mm, each low bound at most its high bound. */
DependentRenderingImageFilter::BoxType
BoxOption(const std::string & text, const char * option)
{
  const auto v = ParseNumberList(text, 6, option);
  for (int a = 0; a < 3; ++a)
  {
    if (!(v[2 * a] <= v[2 * a + 1]))
    {
      throw UserError(option, "'" + text + "': each low bound must be at most its high bound (X0,X1,Y0,Y1,Z0,Z1)");
    }
  }
  return { { v[0], v[1], v[2], v[3], v[4], v[5] } };
}

/** "x>MM", "y<MM", ... (LPS, mm; "cursor" for the cursor's coordinate): keeps the side where the
 * inequality holds, by narrowing the clip box. */
void
ClipPlaneOption(const std::string & text, const std::vector<double> & cursor,
                DependentRenderingImageFilter::BoxType & box)
{
  const char * option = "--clip-plane";
  const std::string form = "'" + text + "' is not of the form x>MM, x<MM, y>MM, ... (MM a number or 'cursor')";
  if (text.size() < 3 || (text[1] != '>' && text[1] != '<'))
  {
    throw UserError(option, form);
  }
  const char axisName = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  const int axis = axisName == 'x' ? 0 : (axisName == 'y' ? 1 : (axisName == 'z' ? 2 : -1));
  if (axis < 0)
  {
    throw UserError(option, form);
  }
  const std::string value = text.substr(2);
  double mm = 0.0;
  if (value == "cursor")
  {
    if (cursor.empty())
    {
      throw UserError(option, "'" + text + "' needs --cursor");
    }
    mm = cursor[axis];
  }
  else
  {
    mm = ParseNumberList(value, 1, option)[0];
  }
  if (text[1] == '>')
  {
    box[2 * axis] = std::max(box[2 * axis], mm);
  }
  else
  {
    box[2 * axis + 1] = std::min(box[2 * axis + 1], mm);
  }
}

std::vector<PiecewiseLinearTransferFunction::OpacityPoint>
OpacityOption(const std::string & text, const char * option)
{
  try
  {
    return ParseOpacityPoints(text);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError(option, e.what());
  }
}

std::vector<PiecewiseLinearTransferFunction::ColorPoint>
ColorOption(const std::string & text, const char * option)
{
  try
  {
    return ParseColorPoints(text);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError(option, e.what());
  }
}

/** "c:w:a:r:g:b,..." materials (centre, width, opacity per mm, diffuse colour). */
MaterialTransferFunction::Pointer
MaterialsOption(const std::string & text, const PhongParameters & phong)
{
  auto f = MaterialTransferFunction::New();
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ','))
  {
    std::vector<double> v;
    std::stringstream fields(item);
    std::string field;
    while (std::getline(fields, field, ':'))
    {
      char * end = nullptr;
      const double x = std::strtod(field.c_str(), &end);
      if (field.empty() || *end != '\0' || !std::isfinite(x))
      {
        throw UserError("--ref-materials", "'" + item + "' is not of the form c:w:a:r:g:b");
      }
      v.push_back(x);
    }
    if (v.size() != 6)
    {
      throw UserError("--ref-materials", "'" + item + "' is not of the form c:w:a:r:g:b");
    }
    MaterialTransferFunction::Material m;
    m.Center = v[0];
    m.Width = v[1];
    m.Opacity = v[2];
    for (int k = 0; k < 3; ++k)
    {
      m.Ambient[k] = phong.Ambient * v[3 + k];
      m.Diffuse[k] = phong.Diffuse * v[3 + k];
      m.Specular[k] = phong.Specular;
    }
    m.SpecularExponent = phong.Exponent;
    try
    {
      f->AddMaterial(m);
    }
    catch (const itk::ExceptionObject &)
    {
      throw UserError("--ref-materials", "'" + item + "': width must be > 0, opacity and colour in [0,1]");
    }
  }
  if (f->GetMaterials().empty())
  {
    throw UserError("--ref-materials", "no material given");
  }
  return f;
}

itk::Size<2>
ParseSize(const std::string & text)
{
  std::string t = text;
  for (char & c : t)
  {
    if (c == 'x' || c == 'X')
    {
      c = ',';
    }
  }
  std::vector<double> v;
  try
  {
    v = ParseNumberList(t, 2, "--size");
  }
  catch (const UserError &)
  {
    throw UserError("--size", "'" + text + "' is not of the form WxH");
  }
  for (double x : v)
  {
    if (!(x >= 1.0) || x > 16384.0 || std::floor(x) != x)
    {
      throw UserError("--size", "'" + text + "': width and height must be whole numbers from 1 to 16384");
    }
  }
  itk::Size<2> s;
  s[0] = static_cast<itk::SizeValueType>(v[0]);
  s[1] = static_cast<itk::SizeValueType>(v[1]);
  return s;
}


} // namespace depvr
