#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "engine/edit/command_table.h"
#include "engine/edit/command_types.h"
#include "engine/edit/commands.h"

// command_to_json: a command struct to its JSON object, through the table's fields; a number
// and a name are written in the form they were read in.

namespace lapedit {

using nlohmann::json;

namespace {

//! Writes the fields of one command into its JSON object.
class Writer {
public:
    explicit Writer(json& j) : j_(j) {}

    template <class T, class... Extra>
    void operator()(const char* key, const T& member, const Extra&... extra) {
        j_[key] = write(member, extra...);
    }
    template <class T, class... Extra>
    void operator()(const char* key, const std::optional<T>& member, const Extra&... extra) {
        if (member)
            j_[key] = write(*member, extra...);
    }

private:
    static json write(int v) { return v; }
    static json write(bool v) { return v; }
    static json write(const std::string& v) { return v; }
    static json write(const Real& v) {
        switch (v.form) {
            case Real::Form::Signed:
                return static_cast<std::int64_t>(v.bits);
            case Real::Form::Unsigned:
                return v.bits;
            case Real::Form::Float:
                break;
        }
        return v.value;
    }
    template <class E>
    static json write(const Named<E>& v, const NameTable<E>& names) {
        return v.name ? v.name : name_in(names, v.value);
    }
    template <class T, size_t N>
    static json write(const std::array<T, N>& a) {
        json out = json::array();
        for (const T& e : a)
            out.push_back(write(e));
        return out;
    }
    static json write(const std::vector<int>& v) { return v; }
    static json write(const TransformGroupCommand::Matrix& m) {
        json out = json::array();
        for (const auto& row : m)
            out.push_back(write(row));
        return out;
    }
    static json write(const std::vector<Point>& v, size_t) {
        json out = json::array();
        for (const Point& p : v)
            out.push_back(write(p));
        return out;
    }
    static json write(const GroupRotation& r) {
        return {{"axis", write(r.axis)}, {"degrees", write(r.degrees)}};
    }
    static json write(const std::variant<Real, Point>& s) {
        return std::visit([](const auto& v) { return write(v); }, s);
    }
    static json write(const SettingValue& v) {
        return std::visit([](const auto& x) { return write(x); }, v);
    }

    json& j_;
};

}  // namespace

json command_to_json(const Command& command) {
    json j = json::object();
    j["type"] = command_type(command);
    std::visit(
        [&](const auto& c) {
            Writer w(j);
            command_table::for_each_field(w, c);
            if (c.failed)
                j[kFailedMember] = *c.failed;
        },
        command);
    return j;
}

}  // namespace lapedit
