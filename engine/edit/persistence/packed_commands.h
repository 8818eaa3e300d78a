#pragma once

//! \file A list of commands kept as one byte buffer (each command's CBOR encoding, end to end)
//! instead of a tree of JSON nodes per command: a command held for a whole session costs about
//! what its text costs on disk, so a session of millions of commands fits in memory
//! (docs/robustness.md, "Budgets"). Reading an element decodes it into a command's JSON object
//! (CommandJson).

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

#include "engine/edit/commands.h"

namespace lapedit {

class PackedCommands {
public:
    PackedCommands() = default;
    //! Packs every command of `commands` (the timeline an Editor records, a test's list).
    PackedCommands(const std::vector<CommandJson>& commands);  // NOLINT: implicit on purpose
    PackedCommands(std::initializer_list<CommandJson> commands);

    size_t size() const { return ends_.size(); }
    bool empty() const { return ends_.empty(); }
    //! Bytes held: the encodings and one offset per command.
    size_t bytes() const { return bytes_.capacity() + ends_.capacity() * sizeof(std::uint64_t); }

    void push_back(const CommandJson& command);
    void clear();
    //! Command `i`, decoded (a new tree: changing it does not change the list).
    CommandJson operator[](size_t i) const;
    CommandJson at(size_t i) const;
    CommandJson back() const { return (*this)[size() - 1]; }
    //! Every command decoded, in order.
    std::vector<CommandJson> to_vector() const;

    bool operator==(const PackedCommands& other) const {
        return ends_ == other.ends_ && bytes_ == other.bytes_;
    }
    bool operator!=(const PackedCommands& other) const { return !(*this == other); }

    //! Decodes while iterating: `for (const CommandJson& c : list)` sees one tree at a time.
    class const_iterator {
    public:
        using iterator_category = std::input_iterator_tag;
        using value_type = CommandJson;
        using difference_type = std::ptrdiff_t;
        using pointer = void;
        using reference = CommandJson;
        const_iterator(const PackedCommands* list, size_t i) : list_(list), i_(i) {}
        CommandJson operator*() const { return (*list_)[i_]; }
        const_iterator& operator++() {
            ++i_;
            return *this;
        }
        bool operator==(const const_iterator& o) const { return i_ == o.i_; }
        bool operator!=(const const_iterator& o) const { return i_ != o.i_; }

    private:
        const PackedCommands* list_;
        size_t i_;
    };
    const_iterator begin() const { return {this, 0}; }
    const_iterator end() const { return {this, size()}; }

private:
    std::vector<std::uint8_t> bytes_;
    std::vector<std::uint64_t> ends_;  // command i is bytes_[ends_[i-1], ends_[i])
};

//! The commands as a JSON array (a session file's "commands").
nlohmann::json to_json_array(const PackedCommands& commands);

}  // namespace lapedit
