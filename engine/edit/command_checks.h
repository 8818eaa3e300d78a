#pragma once

//! \file The checks of a command that need neither mesh nor document, internal to engine/edit's
//! command_*.cpp files: command_from_json (command_read.cpp) runs them on what it read,
//! check_command on a struct built in code. The checks that need the mesh or the document are
//! apply_command's (engine/edit/commands.cpp).

#include <string>
#include <utility>

#include "engine/edit/command_types.h"
#include "engine/edit/deform_options.h"

namespace lapedit::command_table {

//! Names the command at fault: every message starts with its type ("move_anchor: ...").
class CommandFault {
public:
    explicit CommandFault(std::string type) : type_(std::move(type)) {}

    //! \throw InvalidInputException "<type>: <what>"
    [[noreturn]] void fail(const std::string& what) const;
    const std::string& type() const { return type_; }

private:
    std::string type_;
};

//! The ranges of `command`'s values and the rules between its arguments (`count` at least 1,
//! a screenshot's plain file name, "matrix" or the parts of a transform, the settings' ranges).
//! \throw InvalidInputException through `fault`
void check_ranges(const CommandFault& fault, const Command& command);

//! Why `name` is not a choice of option `o` ("" if it is one: a canonical name or an old
//! spelling).
std::string choice_error(const DeformOption& o, const std::string& name);

}  // namespace lapedit::command_table
