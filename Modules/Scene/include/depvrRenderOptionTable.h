#ifndef depvrRenderOptionTable_h
#define depvrRenderOptionTable_h

#include "CLI/CLI.hpp"
#include "depvrRenderDescription.h"
#include <functional>
#include <string>
#include <variant>
#include <vector>

namespace depvr
{
/** \class RenderOption
 * \brief One option of the render description: its long name (`--name` on the command line,
 * `"name"` in a scene file), the member it sets, its unit, help, and the commands it belongs to.
 *
 * The member's type says how it is parsed: text, number, whole number, a frame index (refuses
 * negative values), a flag (bool), or a repeatable text (one element per occurrence). Its
 * default is the member's initial value in RenderDescription.
 * \sa RenderOptionTable, AddRenderOptions
 */
struct RenderOption
{
  using Member = std::variant<std::string RenderDescription::*, double RenderDescription::*,
                              unsigned int RenderDescription::*, uint64_t RenderDescription::*,
                              bool RenderDescription::*, std::vector<std::string> RenderDescription::*>;
  /** Where the options of a command go in its --help: the command's own ones (`--output`,
   * `--pixel` or bench's) follow `--dependent`. */
  std::string Name;
  std::string ShortName; // one letter, or empty
  Member Target;
  std::string Unit; // "mm", "deg", ...; empty for texts without one
  std::string Help;
  unsigned int Commands; // RenderCommand bits
  bool Required = false;
  bool ShowDefault = false; // --help shows the default
};

/** The options of the render description, in the order of `depvr render --help`. */
const std::vector<RenderOption> &
RenderOptionTable();

/** True when `option` belongs to `command`. */
bool
OptionBelongsTo(const RenderOption & option, RenderCommand command);

/** Declares the options of `command` on a CLI11 app, bound to `description`, with the table's
 * help and defaults and the footer on default transfer functions. `commandOptions`, if given,
 * declares the command's own options after `--dependent` (bench's). */
void
AddRenderOptions(CLI::App & app, RenderDescription & description, RenderCommand command,
                 const std::function<void(CLI::App &)> & commandOptions = {});

} // namespace depvr

#endif
