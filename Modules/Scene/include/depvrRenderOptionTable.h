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
 * \ingroup depvrScene
 * \sa RenderOptionTable, AddRenderOptions
 */
struct RenderOption
{
  /** A pointer to the RenderDescription member the option sets; its type says how the option is parsed. */
  using Member = std::variant<std::string RenderDescription::*, double RenderDescription::*,
                              unsigned int RenderDescription::*, uint64_t RenderDescription::*,
                              bool RenderDescription::*, std::vector<std::string> RenderDescription::*>;
  /** The long name: `--name` on the command line, "name" in a scene file. Where the options of a
   * command go in its --help: the command's own ones (`--output`, `--pixel` or bench's) follow
   * `--dependent`. */
  std::string Name;
  /** One letter, or empty. */
  std::string ShortName; // one letter, or empty
  /** The member the option sets. */
  Member Target;
  /** "mm", "deg", ...; empty for texts without one. */
  std::string Unit; // "mm", "deg", ...; empty for texts without one
  /** The --help text. */
  std::string Help;
  /** The RenderCommand bits of the commands it belongs to. */
  unsigned int Commands; // RenderCommand bits
  /** Whether the option must be given (default no). */
  bool Required = false;
  /** Whether --help shows the default (default no). */
  bool ShowDefault = false; // --help shows the default
};

/** \brief The options of the render description, in the order of `depvr render --help`.
 * \ingroup depvrScene */
const std::vector<RenderOption> &
RenderOptionTable();

/** \brief True when `option` belongs to `command`.
 * \ingroup depvrScene */
bool
OptionBelongsTo(const RenderOption & option, RenderCommand command);

/** \brief Declares the options of `command` on a CLI11 app, bound to `description`, with the table's
 * help and defaults and the footer on default transfer functions. `commandOptions`, if given,
 * declares the command's own options after `--dependent` (bench's).
 * \ingroup depvrScene */
void
AddRenderOptions(CLI::App & app, RenderDescription & description, RenderCommand command,
                 const std::function<void(CLI::App &)> & commandOptions = {});

} // namespace depvr

#endif
