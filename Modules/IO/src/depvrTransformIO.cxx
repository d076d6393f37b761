// Reading an ITK transform file: ReadAffineTransform, with the checks of its parameter text
// that ITK's reader does not make (depvrVolumeIO.h).
#include "depvrVolumeIO.h"
#include "depvrIOInternal.h"

#include "itkAffineTransform.h"
#include "itkEuler3DTransform.h"
#include "itkIdentityTransform.h"
#include "itkTransformFactoryBase.h"
#include "itkTransformFileReader.h"
#include "itkTranslationTransform.h"
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace depvr
{
using io_detail::CheckReadableFile;
using io_detail::Describe;
using io_detail::EndsWith;
using io_detail::Lower;
using io_detail::QuietStderr;

namespace
{
/** ITK's text transform reader fills missing parameters with 0, ignores extra ones and stops at
 * the first token it cannot read (nan, inf, junk), so a damaged file moved the dependent without
 * a word. A text file (.tfm, .txt: the extensions ITK reads as text) must have a Parameters line
 * with exactly the transform's number of finite numbers and, where the class has fixed
 * parameters, a FixedParameters line with as many; keys are read as ITK reads them (trimmed,
 * up to the first ':'), and every such line is checked. */
void
CheckTransformParameterText(const std::string & path, const itk::TransformBaseTemplate<double> & t)
{
  const std::string lower = Lower(path);
  if (!EndsWith(lower, ".tfm") && !EndsWith(lower, ".txt"))
  {
    return; // HDF5 or MATLAB: ITK's binary readers check their own counts
  }
  // The counts of a new transform of the class: the one read has the file's.
  const itk::LightObject::Pointer fresh = t.CreateAnother();
  const auto * blank = dynamic_cast<const itk::TransformBaseTemplate<double> *>(fresh.GetPointer());
  if (!blank)
  {
    return;
  }
  const std::size_t expected[2] = { blank->GetNumberOfParameters(), blank->GetFixedParameters().Size() };
  const char * names[2] = { "Parameters", "FixedParameters" };
  // Files of ITK before 4.x have no ComputeZYX flag after an Euler3DTransform's centre.
  const bool euler = dynamic_cast<const itk::Euler3DTransform<double> *>(&t) != nullptr;
  auto trim = [](const std::string & x) {
    const auto first = x.find_first_not_of(" \t\r");
    const auto last = x.find_last_not_of(" \t\r");
    return first == std::string::npos ? std::string() : x.substr(first, last - first + 1);
  };
  std::ifstream in(path);
  std::string line;
  bool seen[2] = { false, false };
  while (std::getline(in, line))
  {
    const auto colon = line.find(':');
    if (colon == std::string::npos)
    {
      continue;
    }
    const std::string key = trim(line.substr(0, colon));
    for (int k = 0; k < 2; ++k)
    {
      if (key != names[k])
      {
        continue;
      }
      seen[k] = true;
      std::istringstream tokens(line.substr(colon + 1));
      std::string token;
      std::size_t count = 0;
      while (tokens >> token)
      {
        char * end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        if (end != token.c_str() + token.size() || !std::isfinite(v))
        {
          throw UserError(path, std::string(names[k]) + ": '" + token + "' is not a finite number");
        }
        ++count;
      }
      const bool ignored = k == 1 && expected[1] == 0; // ITK ignores them (a translation's)
      const bool oldEuler = k == 1 && euler && count == 3;
      if (count != expected[k] && !ignored && !oldEuler)
      {
        throw UserError(path, std::string(names[k]) + ": " + std::to_string(count) + " numbers, " +
                                t.GetNameOfClass() + " has " + std::to_string(expected[k]));
      }
    }
  }
  for (int k = 0; k < 2; ++k)
  {
    if (!seen[k] && expected[k] > 0)
    {
      throw UserError(path, std::string("no ") + names[k] + " line for " + t.GetNameOfClass());
    }
  }
}
} // namespace

AffineTransformType::ConstPointer
ReadAffineTransform(const std::string & path)
{
  CheckReadableFile(path);
  itk::TransformFactoryBase::RegisterDefaultTransforms();
  auto reader = itk::TransformFileReaderTemplate<double>::New();
  reader->SetFileName(path);
  try
  {
    QuietStderr quiet;
    reader->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError(path, "not a readable ITK transform file (" + Describe(e) + ")");
  }
  catch (const std::exception & e) // ITK's parser throws std::out_of_range on some garbage
  {
    throw UserError(path, std::string("not a readable ITK transform file (") + e.what() + ")");
  }
  const auto * list = reader->GetTransformList();
  if (!list || list->empty())
  {
    throw UserError(path, "holds no transform");
  }
  if (list->size() != 1)
  {
    throw UserError(path, "holds " + std::to_string(list->size()) + " transforms, expected one linear transform");
  }
  const itk::TransformBaseTemplate<double> * read = list->front().GetPointer();
  const auto * t = dynamic_cast<const AffineTransformType *>(read);
  if (dynamic_cast<const itk::IdentityTransform<double, 3> *>(read))
  {
    return AffineTransformType::ConstPointer(itk::AffineTransform<double, 3>::New().GetPointer());
  }
  if (const auto * shift = dynamic_cast<const itk::TranslationTransform<double, 3> *>(read))
  {
    CheckTransformParameterText(path, *read);
    // A translation is rigid: the same map as an affine transform with the identity matrix.
    auto affine = itk::AffineTransform<double, 3>::New();
    affine->SetOffset(shift->GetOffset());
    return AffineTransformType::ConstPointer(affine.GetPointer());
  }
  if (!t)
  {
    throw UserError(path, std::string("transform ") + list->front()->GetNameOfClass() +
                            " is not linear (rigid, similarity or affine)");
  }
  CheckTransformParameterText(path, *read);
  const auto m = t->GetMatrix().GetVnlMatrix();
  double det = vnl_determinant(m);
  if (!std::isfinite(det) || std::abs(det) < 1e-9)
  {
    throw UserError(path, "transform matrix is singular");
  }
  return AffineTransformType::ConstPointer(t);
}

} // namespace depvr
