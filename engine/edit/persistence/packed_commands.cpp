#include "engine/edit/persistence/packed_commands.h"

#include <stdexcept>

namespace lapedit {

PackedCommands::PackedCommands(const std::vector<CommandJson>& commands) {
    for (const CommandJson& c : commands)
        push_back(c);
}

PackedCommands::PackedCommands(std::initializer_list<CommandJson> commands) {
    for (const CommandJson& c : commands)
        push_back(c);
}

void PackedCommands::push_back(const CommandJson& command) {
    nlohmann::json::to_cbor(command, bytes_);  // appends
    ends_.push_back(bytes_.size());
}

void PackedCommands::clear() {
    bytes_.clear();
    ends_.clear();
}

CommandJson PackedCommands::operator[](size_t i) const {
    const std::uint64_t begin = i == 0 ? 0 : ends_[i - 1];
    return nlohmann::json::from_cbor(bytes_.begin() + static_cast<std::ptrdiff_t>(begin),
                                     bytes_.begin() + static_cast<std::ptrdiff_t>(ends_[i]));
}

CommandJson PackedCommands::at(size_t i) const {
    if (i >= size()) {
        throw std::out_of_range("PackedCommands::at: index " + std::to_string(i) + " of " +
                                std::to_string(size()));
    }
    return (*this)[i];
}

std::vector<CommandJson> PackedCommands::to_vector() const {
    std::vector<CommandJson> list;
    list.reserve(size());
    for (size_t i = 0; i < size(); ++i)
        list.push_back((*this)[i]);
    return list;
}

nlohmann::json to_json_array(const PackedCommands& commands) {
    nlohmann::json array = nlohmann::json::array();
    for (size_t i = 0; i < commands.size(); ++i)
        array.push_back(commands[i]);
    return array;
}

}  // namespace lapedit
