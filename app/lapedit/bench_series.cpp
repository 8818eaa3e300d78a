// The plot's series, from a run's figures or from the JSON a run wrote: write_plot draws what
// SizeFigures holds, and read_plot_figures fills exactly the figures it reads, so that the same
// run gives the same image either way.
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <functional>
#include <utility>

#include "app/lapedit/bench_editor_path.h"
#include "app/lapedit/bench_plot.h"
#include "app/lapedit/bench_report.h"
#include "engine/edit/persistence/json_read.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"

namespace lapedit {

namespace {

using nlohmann::json;

// A run's JSON is tens of kilobytes per size.
constexpr std::uint64_t kMaxRunBytes = std::uint64_t{64} << 20;
constexpr std::size_t kMaxRunSizes = 64;

// The linear methods with an editor-path series (ARAP's move is drawn too), whose handle drag
// gives the editor's frame limit its place.
constexpr std::array<EditingMethod, 3> kLinearEditorMethods = {
    EditingMethod::LeastSquares, EditingMethod::Hard, EditingMethod::Bilaplacian};

const EditorPathFigures& editor_path_of(const SizeFigures& s, EditingMethod method) {
    const auto it = std::find_if(s.editor_path.begin(), s.editor_path.end(),
                                 [&](const auto& p) { return p.first == method; });
    static const EditorPathFigures unmeasured;
    return it == s.editor_path.end() ? unmeasured : it->second;
}

// The editor's frame limit where a linear method's handle drag was measured: a handle moves
// one basis column.
double editor_frame_limit_of(const SizeFigures& s, const BenchContext& ctx) {
    for (const EditingMethod m : kLinearEditorMethods) {
        if (std::isfinite(editor_path_of(s, m).handle.preview))
            return editor_frame_limit_seconds(s.vertices, 1, ctx);
    }
    return kNotMeasured;
}

// --- Reading a run's JSON ---

// Where the parser is in the document (keys and array indices from the root), kept up to date
// by parse_json_bounded's callback, so that a syntax error names the field it stopped in.
class JsonPosition {
public:
    bool on_event(json::parse_event_t event, const json& parsed) {
        switch (event) {
            case json::parse_event_t::object_start:
                frames_.push_back({false, 0, {}});
                break;
            case json::parse_event_t::array_start:
                frames_.push_back({true, 0, {}});
                break;
            case json::parse_event_t::key:
                if (!frames_.empty())
                    frames_.back().key = parsed.is_string() ? parsed.get<std::string>() : "?";
                break;
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end:
                if (!frames_.empty())
                    frames_.pop_back();
                next();
                break;
            case json::parse_event_t::value:
                next();
                break;
        }
        return true;
    }

    //! "sizes[1].arap.local_step_s"; empty at the root.
    std::string path() const {
        std::string s;
        for (const Frame& f : frames_) {
            if (f.array) {
                s += "[" + std::to_string(f.index) + "]";
            } else if (!f.key.empty()) {
                // A hostile key cannot make a huge message.
                s += (s.empty() ? "" : ".") + f.key.substr(0, 40);
            }
        }
        return s;
    }

private:
    struct Frame {
        bool array;
        int index;
        std::string key;
    };
    void next() {
        if (!frames_.empty() && frames_.back().array)
            ++frames_.back().index;
    }
    std::vector<Frame> frames_;
};

// A value as a message shows it, shortened.
std::string shown_value(const json& value) {
    const std::string text = value.dump();
    return text.size() > 40 ? text.substr(0, 40) + "..." : text;
}

std::string field_of(const std::string& at, const std::string& key) {
    return at.empty() ? key : at + "." + key;
}

[[noreturn]] void fail_field(const std::string& field, const std::string& what) {
    throw InvalidInputException("\"" + field + "\" " + what);
}

// The object `key` of `parent` (an object), or null when it has none.
const json* optional_object(const json& parent, const std::string& at, const std::string& key) {
    const auto it = parent.find(key);
    if (it == parent.end())
        return nullptr;
    if (!it->is_object())
        fail_field(field_of(at, key), "must be an object, got " + shown_value(*it));
    return &*it;
}

const json& required_object(const json& parent, const std::string& at, const std::string& key) {
    const json* o = optional_object(parent, at, key);
    if (!o)
        fail_field(field_of(at, key), "is missing");
    return *o;
}

// A figure in seconds (or GB/s): a finite number, or null for one the run could not measure.
double run_figure(const json& parent, const std::string& at, const char* key) {
    const auto it = parent.find(key);
    if (it == parent.end())
        fail_field(field_of(at, key), "is missing");
    if (it->is_null())
        return kNotMeasured;
    if (!it->is_number())
        fail_field(field_of(at, key),
                   "must be a number (null: not measured), got " + shown_value(*it));
    const double v = it->get<double>();
    if (!std::isfinite(v))
        fail_field(field_of(at, key), "must be finite, got " + shown_value(*it));
    return v;
}

template <class Figures>
struct FigureField {
    const char* key;
    double Figures::*member;
};

// What the series read of each method's kernel figures.
constexpr FigureField<LinearFigures> kFrameFields[] = {
    {"frame_basis_product_s", &LinearFigures::product},
    {"frame_normals_s", &LinearFigures::normals},
    {"frame_buffer_s", &LinearFigures::buffer}};
constexpr FigureField<LinearFigures> kLeastSquaresReferenceFields[] = {
    {"frame_sweep_solve_s", &LinearFigures::sweep_frame},
    {"limit_12_byte_s", &LinearFigures::limit},
    {"eigen_simplicial_llt_solve_s", &LinearFigures::eigen_solve}};
constexpr FigureField<IterativeFigures> kArapFields[] = {
    {"local_step_s", &IterativeFigures::local},
    {"global_step_s", &IterativeFigures::global},
    {"cgal_deform1_s", &IterativeFigures::cgal_deform}};

template <class Figures, class Fields>
void read_fields(const json& o, const std::string& at, const Fields& fields, Figures& f) {
    for (const FigureField<Figures>& field : fields)
        f.*field.member = run_figure(o, at, field.key);
}

void read_size(const json& size, const std::string& at, SizeFigures& s) {
    const auto vertices = size.find("vertices");
    if (vertices == size.end())
        fail_field(field_of(at, "vertices"), "is missing");
    s.vertices = json_int(*vertices, field_of(at, "vertices"), 1, INT_MAX);
    for (const EditingMethod m : {EditingMethod::LeastSquares, EditingMethod::Bilaplacian}) {
        if (const json* o = optional_object(size, at, to_string(m))) {
            const std::string here = field_of(at, to_string(m));
            LinearFigures f;
            read_fields(*o, here, kFrameFields, f);
            if (m == EditingMethod::LeastSquares)
                read_fields(*o, here, kLeastSquaresReferenceFields, f);
            s.linear.emplace_back(m, f);
        }
    }
    if (const json* o = optional_object(size, at, to_string(EditingMethod::Arap))) {
        IterativeFigures f;
        read_fields(*o, field_of(at, to_string(EditingMethod::Arap)), kArapFields, f);
        s.iterative.emplace_back(EditingMethod::Arap, f);
    }
    // Older runs have no editor path: its series are left out there.
    const json* editor = optional_object(size, at, "editor_path");
    if (!editor)
        return;
    const std::string editor_at = field_of(at, "editor_path");
    std::vector<EditingMethod> methods(kLinearEditorMethods.begin(), kLinearEditorMethods.end());
    methods.push_back(EditingMethod::Arap);
    for (const EditingMethod m : methods) {
        if (const json* o = optional_object(*editor, editor_at, to_string(m))) {
            const std::string here = field_of(editor_at, to_string(m));
            EditorPathFigures f;
            f.vertices = s.vertices;
            f.handle.preview = run_figure(required_object(*o, here, "handle_drag"),
                                          field_of(here, "handle_drag"), "preview_median_s");
            s.editor_path.emplace_back(m, f);
        }
    }
}

std::vector<SizeFigures> read_run(const json& run, BenchContext& ctx) {
    if (!run.is_object())
        throw InvalidInputException("is not a bench run (not a JSON object)");
    const double bandwidth =
        run_figure(required_object(run, "", "machine"), "machine", "read_bandwidth_GBps");
    if (!(bandwidth > 0))
        fail_field(
            "machine.read_bandwidth_GBps",
            "must be a positive number, got " + shown_value(run["machine"]["read_bandwidth_GBps"]));
    ctx.bandwidth_gbs = bandwidth;
    const auto sizes = run.find("sizes");
    if (sizes == run.end())
        fail_field("sizes", "is missing");
    if (!sizes->is_array() || sizes->empty() || sizes->size() > kMaxRunSizes)
        fail_field("sizes", "must be an array of 1 to " + std::to_string(kMaxRunSizes) +
                                " sizes, got " + shown_value(*sizes));
    std::vector<SizeFigures> figures;
    for (std::size_t i = 0; i < sizes->size(); ++i) {
        const std::string at = "sizes[" + std::to_string(i) + "]";
        const json& size = (*sizes)[i];
        if (!size.is_object())
            fail_field(at, "must be an object, got " + shown_value(size));
        read_size(size, at, figures.emplace_back());
    }
    return figures;
}

}  // namespace

std::vector<SizeFigures> read_plot_figures(const std::string& path, BenchContext& ctx) {
    const std::string who = "lapedit bench";
    const std::string text = read_input_file(path, who.c_str(), kMaxRunBytes);
    JsonPosition position;
    json run;
    try {
        run = parse_json_bounded(text, who, path, kMaxJsonDepth,
                                 [&](int, json::parse_event_t event, json& parsed) {
                                     return position.on_event(event, parsed);
                                 });
    } catch (const IOException& e) {
        const std::string where = position.path();
        throw IOException(std::string(e.what()) + (where.empty() ? "" : " (in \"" + where + "\")"));
    }
    try {
        return read_run(run, ctx);
    } catch (const InvalidInputException& e) {
        throw InvalidInputException(who + ": " + path + ": " + e.what());
    }
}

void write_plot(const std::string& path, const std::vector<SizeFigures>& sizes,
                const BenchContext& ctx) {
    using Rgb = std::array<std::uint8_t, 3>;
    using Figure = std::function<double(const SizeFigures&)>;
    struct Style {
        bool dashed = false, hollow = false;
    };
    auto series = [&](const std::string& label, Rgb rgb, Style style, const Figure& get) {
        PlotSeries p;
        p.label = label;
        p.rgb = rgb;
        p.dashed = style.dashed;
        p.hollow = style.hollow;
        for (const SizeFigures& s : sizes) {
            p.x.push_back(s.vertices);
            p.y.push_back(get(s) * 1e3);
        }
        return p;
    };
    auto ls = [](const SizeFigures& s) -> const LinearFigures& {
        return s.linear_of(EditingMethod::LeastSquares);
    };
    auto arap = [](const SizeFigures& s) -> const IterativeFigures& {
        return s.iterative_of(EditingMethod::Arap);
    };
    auto preview = [](EditingMethod m) -> Figure {
        return [m](const SizeFigures& s) { return editor_path_of(s, m).handle.preview; };
    };
    const Style kernel{}, editor{false, true}, reference{true, false};
    const std::vector<PlotSeries> all = {
        series("LS frame, basis", {200, 30, 30}, kernel, [&](auto& s) { return ls(s).frame(); }),
        series("LS frame, sweep", {240, 140, 40}, kernel,
               [&](auto& s) { return ls(s).sweep_frame + ls(s).normals + ls(s).buffer; }),
        series("Bi-Lap frame, basis", {40, 120, 200}, kernel,
               [](auto& s) { return s.linear_of(EditingMethod::Bilaplacian).frame(); }),
        series("ARAP iteration", {40, 160, 60}, kernel,
               [&](auto& s) { return arap(s).local + arap(s).global; }),
        series("LS editor preview", {170, 0, 110}, editor, preview(EditingMethod::LeastSquares)),
        series("Hard editor preview", {0, 165, 165}, editor, preview(EditingMethod::Hard)),
        series("Bi-Lap editor preview", {20, 40, 140}, editor, preview(EditingMethod::Bilaplacian)),
        series("ARAP editor move", {125, 80, 0}, editor, preview(EditingMethod::Arap)),
        series("LS 12-byte limit", {120, 120, 120}, reference,
               [&](auto& s) { return ls(s).limit; }),
        series("Editor frame limit", {215, 165, 0}, reference,
               [&](auto& s) { return editor_frame_limit_of(s, ctx); }),
        series("Eigen LLT solve (LS)", {150, 60, 180}, reference,
               [&](auto& s) { return ls(s).eigen_solve; }),
        series("CGAL deform(1)", {20, 20, 20}, reference,
               [&](auto& s) { return arap(s).cgal_deform; }),
    };
    write_log_log_plot(path, "Drag frame time, armadillo: kernels and editor path", "vertices",
                       "ms", all);
}

}  // namespace lapedit
