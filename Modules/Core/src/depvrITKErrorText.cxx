#include "depvrITKErrorText.h"

#include <cctype>

namespace depvr
{
namespace
{
bool
IsHex(char c)
{
  return std::isxdigit(static_cast<unsigned char>(c)) != 0;
}

/** Length of "(0x<hex>)" at s[i], or 0 when there is none. */
std::size_t
AddressAt(const std::string & s, std::size_t i)
{
  if (s.compare(i, 3, "(0x") != 0)
  {
    return 0;
  }
  std::size_t j = i + 3;
  while (j < s.size() && IsHex(s[j]))
  {
    ++j;
  }
  return (j > i + 3 && j < s.size() && s[j] == ')') ? j + 1 - i : 0;
}

std::string
Trimmed(const std::string & s)
{
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b])))
  {
    ++b;
  }
  while (e > b && (std::isspace(static_cast<unsigned char>(s[e - 1])) || s[e - 1] == '.'))
  {
    --e;
  }
  return s.substr(b, e - b);
}
} // namespace

std::string
ITKErrorText(const std::string & description, const std::string & fallback)
{
  // The first line with something on it: ITK puts file and line details on later lines.
  std::string line;
  std::size_t start = 0;
  while (start <= description.size())
  {
    std::size_t nl = description.find('\n', start);
    if (nl == std::string::npos)
    {
      nl = description.size();
    }
    line = Trimmed(description.substr(start, nl - start));
    if (!line.empty())
    {
      break;
    }
    start = nl + 1;
  }
  for (const char * prefix : { "itk::ERROR:", "ITK ERROR:" })
  {
    const std::string p(prefix);
    if (line.compare(0, p.size(), p) == 0)
    {
      line = Trimmed(line.substr(p.size()));
    }
  }
  // "ClassName(0x...): why" -> "why"; any other "(0x...)" is dropped where it stands.
  std::string out;
  for (std::size_t i = 0; i < line.size();)
  {
    const std::size_t n = AddressAt(line, i);
    if (n == 0)
    {
      out += line[i++];
      continue;
    }
    std::size_t nameStart = out.size();
    while (nameStart > 0 && (std::isalnum(static_cast<unsigned char>(out[nameStart - 1])) || out[nameStart - 1] == '_' ||
                             out[nameStart - 1] == ':'))
    {
      --nameStart;
    }
    i += n;
    if (nameStart == 0 && i < line.size() && line[i] == ':')
    {
      out.clear(); // the object that threw, at the start: the reason follows
      ++i;
    }
  }
  out = Trimmed(out);
  return out.empty() ? fallback : out;
}

std::string
ITKErrorText(const itk::ExceptionObject & e, const std::string & fallback)
{
  return ITKErrorText(std::string(e.GetDescription() ? e.GetDescription() : ""), fallback);
}

} // namespace depvr
