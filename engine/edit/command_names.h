#pragma once

//! \file Commands in words, for a person: the undo history's lines and the undo and redo
//! messages ("Move anchor on vertex 12", "Add handle group (60 vertices)").

#include <string>

#include "engine/edit/command_types.h"

namespace lapedit {

//! A short sentence naming what `command` does and what it acts on, capitalised, no period;
//! "(failed)" appended when its work failed.
std::string describe_command(const Command& command);

}  // namespace lapedit
