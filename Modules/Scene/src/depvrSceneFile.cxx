#include "depvrSceneFile.h"

#include "depvrCommandLineParsing.h"
#include "depvrError.h"
#include "depvrRenderOptionTable.h"
#include "nlohmann/json.hpp"
#include <fstream>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <type_traits>

namespace depvr
{
namespace
{
std::string
OptionName(const std::string & arg)
{
  if (arg.rfind("--", 0) != 0)
  {
    return {};
  }
  const auto eq = arg.find('=');
  return arg.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
}

std::string
ScalarText(const nlohmann::json & v, const std::string & key)
{
  if (v.is_string())
  {
    if (v.get<std::string>().empty())
    {
      throw UserError("--scene", "key '" + key + "' has an empty value");
    }
    return v.get<std::string>();
  }
  if (v.is_number_integer())
  {
    return std::to_string(v.get<long long>());
  }
  if (v.is_number())
  {
    std::ostringstream s;
    s.precision(17);
    s << v.get<double>();
    return s.str();
  }
  if (v.is_boolean())
  {
    return v.get<bool>() ? "on" : "off";
  }
  throw UserError("--scene", "key '" + key + "' has a value that is not a string, number or boolean");
}
/** The arguments a scene stands for: its keys as long options of `app` (unknown keys are errors),
 * flags as their presence, a repeatable option once per element, other lists joined by commas.
 * Keys in `given` are left out (the command line overrides them) but still checked. */
std::vector<std::string>
SceneArguments(const CLI::App & app, const nlohmann::json & scene, const std::string & scenePath,
               const std::set<std::string> & given)
{
  std::vector<std::string> expanded;
  for (const auto & item : scene.items())
  {
    const std::string & key = item.key();
    const CLI::Option * option = app.get_option_no_throw("--" + key);
    if (!option || key == "scene" || key == "help")
    {
      throw UserError(scenePath, "unknown option '" + key + "'");
    }
    const nlohmann::json & v = item.value();
    if (given.count(key))
    {
      // The command line overrides the scene, but a malformed value is still an error.
      if (option->get_items_expected_max() != 0 && v.is_array())
        for (std::size_t i = 0; i < v.size(); ++i)
          ScalarText(v[i], key);
      else if (option->get_items_expected_max() != 0)
        ScalarText(v, key);
      continue;
    }
    if (option->get_items_expected_max() == 0)
    {
      if (!v.is_boolean())
      {
        throw UserError(scenePath, "option '" + key + "' is a flag: use true or false");
      }
      if (v.get<bool>())
      {
        expanded.push_back("--" + key);
      }
      continue;
    }
    if (v.is_array() && option->get_items_expected_max() > 1)
    {
      // A repeatable option (--clip-plane): one occurrence per element, as on the command line;
      // joined with commas they would read as one malformed value.
      if (v.empty())
      {
        throw UserError(scenePath, "option '" + key + "' has an empty list");
      }
      for (std::size_t i = 0; i < v.size(); ++i)
      {
        expanded.push_back("--" + key);
        expanded.push_back(ScalarText(v[i], key));
      }
      continue;
    }
    std::string text;
    if (v.is_array())
    {
      for (std::size_t i = 0; i < v.size(); ++i)
      {
        text += (i ? "," : "") + ScalarText(v[i], key);
      }
    }
    else
    {
      text = ScalarText(v, key);
    }
    expanded.push_back("--" + key);
    expanded.push_back(text);
  }
  return expanded;
}
} // namespace

std::vector<std::string>
ExpandScene(const CLI::App & app, const std::vector<std::string> & args)
{
  std::string scenePath;
  std::set<std::string> given;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string name = OptionName(args[i]);
    if (name.empty())
    {
      continue;
    }
    given.insert(name);
    if (name == "scene")
    {
      const auto eq = args[i].find('=');
      if (eq != std::string::npos)
      {
        scenePath = args[i].substr(eq + 1);
      }
      else if (i + 1 < args.size())
      {
        scenePath = args[i + 1];
      }
    }
  }
  if (scenePath.empty())
  {
    return args;
  }
  struct stat st;
  if (::stat(scenePath.c_str(), &st) != 0 || S_ISDIR(st.st_mode))
  {
    throw UserError("--scene", "'" + scenePath + "' is not a readable file");
  }
  std::ifstream in(scenePath);
  if (!in)
  {
    throw UserError("--scene", "'" + scenePath + "' cannot be opened");
  }
  nlohmann::json scene;
  try
  {
    scene = nlohmann::json::parse(in);
  }
  catch (const nlohmann::json::exception & e)
  {
    std::string why = e.what();
    const auto colon = why.find("] ");
    throw UserError(scenePath, "malformed JSON (" + (colon == std::string::npos ? why : why.substr(colon + 2)) + ")");
  }
  if (!scene.is_object())
  {
    throw UserError(scenePath, "a scene must be a JSON object of option names");
  }
  std::vector<std::string> expanded = SceneArguments(app, scene, scenePath, given);
  expanded.insert(expanded.end(), args.begin(), args.end());
  return expanded;
}

nlohmann::json
ToSceneJson(const RenderDescription & d, RenderCommand command)
{
  const RenderDescription defaults;
  nlohmann::json scene = nlohmann::json::object();
  for (const RenderOption & spec : RenderOptionTable())
  {
    if (!OptionBelongsTo(spec, command) || spec.Name == "scene")
      continue;
    std::visit(
      [&](auto member) {
        const auto & value = d.*member;
        if (value == defaults.*member)
          return;
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, std::vector<std::string>>)
          scene[spec.Name] = nlohmann::json(value); // one element per occurrence
        else
          scene[spec.Name] = value; // flags are true, numbers numbers, texts texts
      },
      spec.Target);
  }
  return scene;
}

RenderDescription
DescriptionFromScene(const nlohmann::json & scene, RenderCommand command)
{
  if (!scene.is_object())
  {
    throw UserError("scene", "a scene must be a JSON object of option names");
  }
  RenderDescription d;
  CLI::App app;
  AddRenderOptions(app, d, command);
  ParseArguments(app, SceneArguments(app, scene, "scene", {}));
  return d;
}

} // namespace depvr
