#ifndef depvrSceneFile_h
#define depvrSceneFile_h

#include "CLI/CLI.hpp"
#include "depvrRenderDescription.h"
#include "nlohmann/json.hpp"
#include <string>
#include <vector>

namespace depvr
{
/** Applies a --scene FILE.json found in args: its keys are long option names, its values
 * strings, numbers, booleans (on/off, or a flag's presence) or arrays (joined by commas).
 * Returns the arguments with the scene's options placed first and the ones given on the
 * command line left to override them. Throws UserError for unreadable or malformed JSON and
 * unknown keys. */
std::vector<std::string>
ExpandScene(const CLI::App & app, const std::vector<std::string> & args);

/** The scene of a description: every option of `command` whose value differs from the default,
 * with the long name as key (texts as strings, numbers as numbers, flags as true, a repeatable
 * option as an array). `depvr <command> --scene` of it, or DescriptionFromScene, gives the
 * description back (numbers to the last bit). */
nlohmann::json
ToSceneJson(const RenderDescription & d, RenderCommand command);

/** The description a scene holds (its keys as in --scene; unknown keys and malformed values are
 * errors, UserError or CLI11's parse errors). */
RenderDescription
DescriptionFromScene(const nlohmann::json & scene, RenderCommand command);

} // namespace depvr

#endif
