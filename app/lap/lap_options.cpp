#include "app/lap/lap_options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "engine/edit/deform_options.h"
#include "engine/edit/editing_methods.h"
#include "engine/geometry/core/exceptions.h"

namespace lapedit::lap {

[[noreturn]] void fail(const std::string& message) {
    throw InvalidInputException("lap: " + message);
}

namespace {

double to_double(const std::string& flag, const std::string& text) {
    double value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end || !std::isfinite(value)) {
        fail(flag + ": '" + text + "' is not a finite number");
    }
    return value;
}

int to_int(const std::string& flag, const std::string& text) {
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end)
        fail(flag + ": '" + text + "' is not an integer");
    return value;
}

// One row of the flag table: how many values it takes, what they are, and where they go.
struct Flag {
    std::vector<std::string> values;  // names of the values, for messages and usage
    std::string help;
    std::function<void(LapOptions&, const std::vector<std::string>&, const std::string&)> apply;
};

template <class T>
auto set_string(T LapOptions::*member) {
    return [member](LapOptions& o, const std::vector<std::string>& v, const std::string&) {
        o.*member = v[0];
    };
}

auto set_true(bool LapOptions::*member) {
    return [member](LapOptions& o, const std::vector<std::string>&, const std::string&) {
        o.*member = true;
    };
}

// A whole number of at least `min` (an optional member: set when given).
auto at_least(std::optional<int> LapOptions::*member, int min) {
    return [member, min](LapOptions& o, const std::vector<std::string>& v, const std::string& f) {
        o.*member = to_int(f, v[0]);
        if (*(o.*member) < min)
            fail(f + ": must be at least " + std::to_string(min));
    };
}

// A choice read through the enum's one name table (enum_names.h).
template <class E>
auto one_of(E LapOptions::*member, const NameTable<E>& names) {
    return [member, &names](LapOptions& o, const std::vector<std::string>& v,
                            const std::string& flag) {
        const std::optional<E> value = find_name(names, v[0]);
        if (!value)
            fail(flag + ": expected " + name_list(names, "|") + ", got '" + v[0] + "'");
        o.*member = *value;
    };
}

// A numeric option of the editing methods, checked against the range they declare.
void check_method_option(const char* name, double value, const std::string& flag) {
    try {
        check_setting(name, value, flag);
    } catch (const InvalidInputException& e) {
        fail(e.what());
    }
}

std::string flag_values(const DeformOption& row) {
    std::string list;
    for (const std::string& c : row.choices())
        list += (list.empty() ? "" : "|") + c;
    return list;
}

std::pair<std::string, Flag> option_flag(const char* name);

// The table as written, with the flags of deformation options it does not place (a new
// option's) after -tolerance, the last deformation flag.
std::vector<std::pair<std::string, Flag>> with_option_flags(
    std::vector<std::pair<std::string, Flag>> table);

// The flags of the deformation options come from their rows (engine/edit/deform_options.h):
// `-flag value` parsed by the option's kind and checked against its range, a flag without value
// setting the value the row names.
std::pair<std::string, Flag> flag_of(const DeformOption& row, const LapFlag& lap) {
    Flag flag;
    flag.help = lap.help;
    if (lap.value_name) {
        const std::string value = lap.value_name;
        flag.values = {value.empty() ? flag_values(row) : value};
    }
    flag.apply = [&row, &lap](LapOptions& o, const std::vector<std::string>& v,
                              const std::string& f) {
        if (!lap.value_name) {
            const std::string sets = lap.sets;
            if (row.kind == OptionKind::Bool)
                row.set(o.deform, sets == "true");
            else
                row.set(o.deform, sets);
            return;
        }
        switch (row.kind) {
            case OptionKind::Bool:
                if (v[0] != "true" && v[0] != "false")
                    fail(f + ": expected true|false, got '" + v[0] + "'");
                row.set(o.deform, v[0] == "true");
                return;
            case OptionKind::Int: {
                const int i = to_int(f, v[0]);
                check_method_option(row.name, i, f);
                row.set(o.deform, i);
                return;
            }
            case OptionKind::Double: {
                const double d = to_double(f, v[0]);
                check_method_option(row.name, d, f);
                row.set(o.deform, d);
                return;
            }
            case OptionKind::Choice: {
                // Through the enum's name table: old spellings are accepted too.
                try {
                    row.set(o.deform, v[0]);
                } catch (const InvalidInputException&) {
                    fail(f + ": expected " + flag_values(row) + ", got '" + v[0] + "'");
                }
                return;
            }
        }
    };
    return {lap.flag, std::move(flag)};
}

std::pair<std::string, Flag> option_flag(const char* name) {
    for (const DeformOption& row : deform_options()) {
        for (const LapFlag& lap : row.lap) {
            if (name == std::string(lap.flag))
                return flag_of(row, lap);
        }
    }
    throw InvalidInputException(std::string("lap: no deformation option has the flag ") + name);
}

const std::vector<std::pair<std::string, Flag>>& flag_table() {
    using V = std::vector<std::string>;
    static const std::vector<std::pair<std::string, Flag>> table = with_option_flags({
        {"-v",
         {{},
          "verbose printing: timings of build, factorization and solve",
          set_true(&LapOptions::verbose)}},
        {"-batch", {{}, "no display: process and save the outputs", set_true(&LapOptions::batch)}},
        {"-help", {{}, "print this text", set_true(&LapOptions::help)}},
        {"-input_mesh",
         {{"file"}, "the input mesh (.off .obj .ply .stl)", set_string(&LapOptions::input_mesh)}},
        {"-output_mesh",
         {{"file"},
          "write the resulting mesh (.off .obj .ply; .obj carries uvs)",
          set_string(&LapOptions::output_mesh)}},
        {"-input_function",
         {{"file"},
          "one value per vertex per line (nan = unknown)",
          set_string(&LapOptions::input_function)}},
        {"-output_function",
         {{"file"},
          "write the interpolated function, one value per line",
          set_string(&LapOptions::output_function)}},
        {"-output_image",
         {{"file.png"},
          "render the result headlessly to a PNG",
          set_string(&LapOptions::output_image)}},
        {"-image_size",
         {{"W", "H"},
          "size of the -output_image in pixels (default 800 600)",
          [](LapOptions& o, const V& v, const std::string& f) {
              o.image_size = std::pair{to_int(f, v[0]), to_int(f, v[1])};
          }}},
        {"-empty_value",
         {{"v"},
          "input function value that marks an unknown vertex",
          [](LapOptions& o, const V& v, const std::string& f) {
              o.empty_value = to_double(f, v[0]);
          }}},
        {"-curvature",
         {{"file"},
          "write the cotangent mean curvature, one value per line",
          set_string(&LapOptions::curvature)}},
        {"-curvature_naive",
         {{"file"},
          "write the naive curvature |delta| (umbrella)",
          set_string(&LapOptions::curvature_naive)}},
        {"-anchor",
         {{"vertexID", "x", "y", "z"},
          "anchor vertex vertexID at (x, y, z)",
          [](LapOptions& o, const V& v, const std::string& f) {
              o.anchors.push_back(
                  {to_int(f, v[0]), to_double(f, v[1]), to_double(f, v[2]), to_double(f, v[3])});
          }}},
        {"-parameterize",
         {{"file"},
          "parameterize and write 'u v' per vertex per line",
          set_string(&LapOptions::parameterize)}},
        {"-distortion",
         {{"file"},
          "write the per-vertex angle distortion of -parameterize, one value per line",
          set_string(&LapOptions::distortion)}},
        {"-textureMapping",
         {{"image", "coordsFile"},
          "texture the mesh through these uvs",
          [](LapOptions& o, const V& v, const std::string&) {
              o.texture_image = v[0];
              o.texture_coords = v[1];
          }}},
        {"-membrane",
         {{},
          "membrane surface over the anchors (100 random ones when none)",
          set_true(&LapOptions::membrane)}},
        {"-membraneColor",
         {{},
          "membrane, drawing fixed points red and the rest yellow",
          [](LapOptions& o, const V&, const std::string&) {
              o.membrane = o.membrane_color = true;
          }}},
        {"-noInterp",
         {{}, "show the function values without interpolating", set_true(&LapOptions::no_interp)}},
        {"-drawReds",
         {{}, "red colormap instead of the three-channel one", set_true(&LapOptions::draw_reds)}},
        {"-spectral",
         {{"name"},
          "eigenpairs to namevalues.txt and namevectors.txt",
          set_string(&LapOptions::spectral)}},
        option_flag("-umbrella"),
        option_flag("-cotangent"),
        option_flag("-anchor_weight"),
        option_flag("-hard"),
        {"-roi",
         {{"centerID", "radius"},
          "edit only within geodesic radius of centerID",
          [](LapOptions& o, const V& v, const std::string& f) {
              o.roi = std::pair{to_int(f, v[0]), to_double(f, v[1])};
              if (o.roi->second <= 0)
                  fail(f + ": radius must be positive");
          }}},
        option_flag("-roi_handle_boundary"),
        {"-max_input_mb",
         {{"n"},
          "the largest mesh or function file read, in MiB (default 1024)",
          [](LapOptions& o, const V& v, const std::string& f) {
              const int mb = to_int(f, v[0]);
              if (mb < 1 || mb > 9999999)
                  fail(f + ": must be in [1, 9999999]");
              o.max_input_bytes = static_cast<std::uint64_t>(mb) << 20;
          }}},
        {"-max_spectral_mb",
         {{"n"},
          "the most memory a spectral request may need, in MiB (default half the memory)",
          at_least(&LapOptions::max_spectral_mb, 1)}},
        {"-max_spectral_minutes",
         {{"n"},
          "the longest a spectral request may take by its estimate (default 10)",
          at_least(&LapOptions::max_spectral_minutes, 1)}},
        {"-seed",
         {{"n"},
          "random seed of the membrane's sampled fixed vertices (default 1)",
          [](LapOptions& o, const V& v, const std::string& f) {
              const int s = to_int(f, v[0]);
              if (s < 0)
                  fail(f + ": must be >= 0");
              o.random_seed = static_cast<unsigned>(s);
          }}},
        {"-eigs",
         {{"K|all"},
          "how many eigenpairs -spectral computes (default 100, or #V when fewer)",
          [](LapOptions& o, const V& v, const std::string& f) {
              o.eigs = v[0] == "all" ? -1 : to_int(f, v[0]);
              if (*o.eigs == 0 || *o.eigs < -1)
                  fail(f + ": must be positive or 'all'");
          }}},
        {"-mass",
         {{},
          "spectral: the generalized problem L phi = lambda M phi",
          set_true(&LapOptions::mass)}},
        {"-spectral_filter",
         {{"K", "out.off"},
          "rebuild the mesh from its first K eigenvectors",
          [](LapOptions& o, const V& v, const std::string& f) {
              o.spectral_filter_k = to_int(f, v[0]);
              if (*o.spectral_filter_k < 1)
                  fail(f + ": K must be >= 1");
              o.spectral_filter_out = v[1];
          }}},
        {"-dump_matrices",
         {{"dir"},
          "write L, AtA, delta, solution (Matrix Market)",
          set_string(&LapOptions::dump_matrices)}},
        option_flag("-method"),
        option_flag("-iterations"),
        option_flag("-tolerance"),
        // Any other deformation option's flags follow here (with_option_flags).
        {"-param_method",
         {{name_list(parameterization_method_names(), "|")},
          "parameterization method (default square_cut; 'seed' is its old name)",
          one_of(&LapOptions::param_method, parameterization_method_names())}},
        {"-param_edge",
         {{"v1", "v2"},
          "square cut parameterization: cut at the edge v1 v2",
          [](LapOptions& o, const V& v, const std::string& f) {
              o.param_edge = std::pair{to_int(f, v[0]), to_int(f, v[1])};
          }}},
        {"-param_boundary",
         {{name_list(boundary_shape_names(), "|")},
          "harmonic map: boundary shape (default square)",
          one_of(&LapOptions::param_boundary, boundary_shape_names())}},
    });
    return table;
}

std::vector<std::pair<std::string, Flag>> with_option_flags(
    std::vector<std::pair<std::string, Flag>> table) {
    std::vector<std::pair<std::string, Flag>> missing;
    for (const DeformOption& row : deform_options()) {
        for (const LapFlag& lap : row.lap) {
            const bool placed = std::any_of(table.begin(), table.end(),
                                            [&](const auto& r) { return r.first == lap.flag; });
            if (!placed)
                missing.push_back(flag_of(row, lap));
        }
    }
    const auto after = std::find_if(table.begin(), table.end(),
                                    [](const auto& r) { return r.first == "-tolerance"; });
    table.insert(after == table.end() ? table.end() : after + 1, missing.begin(), missing.end());
    return table;
}

}  // namespace

LapOptions parse_lap_options(const std::vector<std::string>& args) {
    LapOptions options;
    std::map<std::string, const std::pair<std::string, Flag>*> flags;
    for (const auto& row : flag_table())
        flags[row.first] = &row;
    flags["parameterize"] =
        flags["-parameterize"];  // the first write-up's spelling, without a dash
    flags["--help"] = flags["-h"] = flags["-help"];

    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        const auto it = flags.find(arg);
        if (it == flags.end()) {
            if (!arg.empty() && arg[0] == '-' && arg.size() > 1) {
                fail("unknown option " + arg + " (lap -help lists them)");
            }
            if (!options.input_mesh.empty()) {
                fail("unexpected argument '" + arg + "': the input mesh is already " +
                     options.input_mesh);
            }
            options.input_mesh = arg;
            continue;
        }
        const std::string& name = it->second->first;
        const Flag& flag = it->second->second;
        // A second value would silently replace the first (-anchor adds one more anchor).
        if (name == "-input_mesh" && !options.input_mesh.empty()) {
            fail(arg + ": the input mesh is already " + options.input_mesh +
                 " (one input mesh per run)");
        }
        if (!flag.values.empty() && name != "-anchor" && options.given.count(name)) {
            fail(arg + " is given twice: the second would replace the first (give it once)");
        }
        options.given.insert(name);
        const size_t count = flag.values.size();
        // A value that is itself a flag means the value was left out ("-output_mesh -v").
        size_t given = 0;
        while (given < count && i + 1 + given < args.size() && !flags.count(args[i + 1 + given])) {
            ++given;
        }
        if (given < count) {
            std::string expected;
            for (const auto& v : flag.values)
                expected += " " + v;
            fail(arg + " expects " + std::to_string(count) + " value" + (count > 1 ? "s" : "") +
                 " (" + expected.substr(1) + "), got " + std::to_string(given));
        }
        const std::vector<std::string> values(args.begin() + i + 1, args.begin() + i + 1 + count);
        flag.apply(options, values, arg);
        i += count;
    }
    options.umbrella = options.deform.weights == Weights::Uniform;
    return options;
}

std::string lap_usage() {
    std::ostringstream out;
    out << "usage: lap input_mesh [options]\n"
           "       lap -batch -input_mesh file [options]\n\noptions:\n";
    for (const auto& [name, flag] : flag_table()) {
        std::string line = "  " + name;
        for (const auto& v : flag.values)
            line += " " + v;
        if (line.size() < 34)
            line.resize(34, ' ');
        out << line << " " << flag.help << "\n";
    }
    out << "  parameterize file                the first write-up's spelling of -parameterize\n";
    return out.str();
}

}  // namespace lapedit::lap
