#include "engine/edit/commands.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <optional>
#include <set>

#include "engine/edit/deformers.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/groups.h"
#include "engine/edit/jobs/jobs.h"
#include "engine/edit/persistence/json_read.h"
#include "engine/geometry/core/exceptions.h"

namespace lapedit {

using nlohmann::json;

namespace {

// ---- argument access with messages that name the command and the argument ------------------

class Args {
public:
    Args(const json& command, const Mesh& mesh) : c_(command), mesh_(mesh) {
        type_ = c_.at("type").get<std::string>();
    }

    const json& command() const { return c_; }
    [[noreturn]] void fail(const std::string& what) const {
        throw InvalidInputException(type_ + ": " + what);
    }
    bool has(const char* key) const {
        used_.insert(key);
        return c_.contains(key);
    }
    const json& raw(const char* key) const {
        used_.insert(key);
        if (!c_.contains(key))
            fail(std::string("missing argument \"") + key + "\"");
        return c_.at(key);
    }
    double number(const char* key) const {
        const json& v = raw(key);
        if (!v.is_number())
            fail(std::string("\"") + key + "\" must be a number");
        const double d = v.get<double>();
        if (!std::isfinite(d))
            fail(std::string("\"") + key + "\" must be finite");
        return d;
    }
    double number(const char* key, double fallback) const {
        return has(key) ? number(key) : fallback;
    }
    int integer(const char* key) const { return integer(raw(key), key); }
    //! Range-checked before narrowing: 4294967296 is not vertex 0.
    int integer(const json& v, const char* key) const {
        try {
            return json_int(v, key, INT_MIN, INT_MAX);
        } catch (const InvalidInputException& e) {
            fail(e.what());
        }
    }
    int integer(const char* key, int fallback) const { return has(key) ? integer(key) : fallback; }
    bool boolean(const char* key) const {
        const json& v = raw(key);
        if (!v.is_boolean())
            fail(std::string("\"") + key + "\" must be true or false");
        return v.get<bool>();
    }
    bool boolean(const char* key, bool fallback) const {
        return has(key) ? boolean(key) : fallback;
    }
    std::string text(const char* key) const {
        const json& v = raw(key);
        if (!v.is_string())
            fail(std::string("\"") + key + "\" must be a string");
        return v.get<std::string>();
    }
    std::string text(const char* key, const std::string& fallback) const {
        return has(key) ? text(key) : fallback;
    }
    int vertex(const char* key) const { return checked_vertex(integer(key), key); }
    int checked_vertex(int v, const char* key) const {
        if (v < 0 || v >= mesh_.num_vertices()) {
            fail(std::string("\"") + key + "\": vertex " + std::to_string(v) +
                 " is out of range (the mesh has " + std::to_string(mesh_.num_vertices()) +
                 " vertices)");
        }
        return v;
    }
    std::vector<int> vertices(const char* key) const {
        const json& v = raw(key);
        if (!v.is_array())
            fail(std::string("\"") + key + "\" must be an array of vertex ids");
        std::vector<int> ids;
        for (const json& e : v) {
            if (!e.is_number_integer())
                fail(std::string("\"") + key + "\" must hold integers");
            ids.push_back(checked_vertex(integer(e, key), key));
        }
        return ids;
    }
    Vector3d point(const char* key) const {
        return point(raw(key), std::string("\"") + key + "\"");
    }
    //! `v` as a point; `what` names it in the message ("\"positions\"[3]").
    Vector3d point(const json& v, const std::string& what) const {
        if (!v.is_array() || v.size() != 3)
            fail(what + " must be [x, y, z]");
        Vector3d p;
        for (int k = 0; k < 3; ++k) {
            if (!v[k].is_number() || !std::isfinite(v[k].get<double>())) {
                fail(what + " must hold three finite numbers");
            }
            p[k] = v[k].get<double>();
        }
        return p;
    }
    template <class T>
    T choice(const char* key, const NameTable<T>& names) const {
        const std::string name = text(key);
        const std::optional<T> value = find_name(names, name);
        if (!value) {
            fail(std::string("\"") + key + "\" must be one of " + name_list(names) + ", got \"" +
                 name + "\"");
        }
        return *value;
    }
    //! A numeric setting, checked against the range the editing methods declare.
    double setting(const char* key, double fallback) const {
        const double value = has(key) ? number(key) : fallback;
        check_setting(key, value, type_);
        return value;
    }
    const std::string& type() const { return type_; }

    //! A misspelt argument must not be silently ignored.
    void reject_unused() const {
        for (const auto& [key, _] : c_.items()) {
            if (key != "type" && !used_.count(key))
                fail("unknown argument \"" + key + "\"");
        }
    }

private:
    mutable std::set<std::string> used_;
    const json& c_;
    const Mesh& mesh_;
    std::string type_;
};

Vector3d rest_or_current(const Mesh& mesh, const Document& doc, int v) {
    const MatrixXd& V = doc.positions ? *doc.positions : mesh.positions();
    return V.row(v).transpose();
}

using Handler = CommandEffects (*)(const Args&, const Mesh&, Document&);

CommandEffects add_anchor(const Args& a, const Mesh& mesh, Document& doc) {
    const int v = a.vertex("vertex");
    if (doc.find_anchor(v) >= 0)
        a.fail("vertex " + std::to_string(v) + " is already anchored");
    if (doc.group_of(v) >= 0)
        a.fail("vertex " + std::to_string(v) + " is in group " +
               std::to_string(doc.groups[doc.group_of(v)].id));
    Anchor anchor;
    anchor.vertex = v;
    anchor.kind = a.choice("kind", anchor_kind_names());
    anchor.target = a.has("position") ? a.point("position") : rest_or_current(mesh, doc, v);
    doc.anchors.push_back(anchor);
    return {.solve = doc.deform.live};
}

CommandEffects move_anchor(const Args& a, const Mesh&, Document& doc) {
    const int v = a.vertex("vertex");
    const int i = doc.find_anchor(v);
    if (i < 0)
        a.fail("vertex " + std::to_string(v) + " is not anchored");
    doc.anchors[i].target = a.point("position");
    return {.solve = doc.deform.live};
}

//! Without anchors the document shows its rest pose (docs/editor.md, "Clearing anchors"): a
//! shape kept with no anchor holding it would jump back the moment the next one is added.
CommandEffects back_to_rest_pose(Document& doc) {
    doc.positions = doc.rest_positions;
    doc.normals = doc.rest_normals;
    return {.reset_positions = true, .field = doc.field.kind != FieldKind::None};
}

CommandEffects remove_anchor(const Args& a, const Mesh&, Document& doc) {
    const int v = a.vertex("vertex");
    const int i = doc.find_anchor(v);
    if (i < 0)
        a.fail("vertex " + std::to_string(v) + " is not anchored");
    doc.anchors.erase(doc.anchors.begin() + i);
    if (!doc.has_constraints())
        return back_to_rest_pose(doc);
    return {.solve = doc.deform.live};
}

CommandEffects clear_anchors(const Args&, const Mesh&, Document& doc) {
    doc.anchors.clear();
    // Groups still hold the shape: solve for them rather than jump back to the rest pose.
    if (!doc.groups.empty())
        return {.solve = doc.deform.live};
    return back_to_rest_pose(doc);
}

CommandEffects apply_shape_as_rest(const Args&, const Mesh& mesh, Document& doc) {
    // The anchors stay where they are, on the new rest pose: nothing moves.
    if (!doc.positions) {
        doc.rest_positions.reset();
        doc.rest_normals.reset();
        doc.rest_id.clear();
        return {};
    }
    doc.rest_positions = doc.positions;
    doc.rest_normals = doc.normals;
    doc.rest_id = *doc.positions == mesh.positions() ? "" : rest_pose_id(*doc.positions);
    if (doc.rest_id.empty()) {
        doc.rest_positions.reset();
        doc.rest_normals.reset();
    }
    for (Anchor& anchor : doc.anchors)
        anchor.target = doc.positions->row(anchor.vertex).transpose();
    // A group's map is of the rest pose: on the new one, where its vertices are is the identity.
    for (Group& g : doc.groups)
        g.affine = Affine34d::Identity();
    return {.rest_changed = true};
}

CommandEffects set_weights(const Args& a, const Mesh&, Document& doc) {
    doc.deform.weights = a.choice("weights", weights_names());
    return {.solve = doc.deform.live && doc.has_constraints(), .field = true};
}

CommandEffects set_anchor_weight(const Args& a, const Mesh&, Document& doc) {
    const double w = a.number("weight");
    check_setting("anchor_weight", w, a.type());
    doc.deform.anchor_weight = w;
    return {.solve = doc.deform.live && doc.has_constraints()};
}

CommandEffects set_method(const Args& a, const Mesh&, Document& doc) {
    doc.deform.method = a.choice("method", deformation_method_names());
    const int iterations = a.integer("iterations", doc.deform.iterations);
    check_setting("iterations", iterations, a.type());
    doc.deform.iterations = iterations;
    doc.deform.tolerance = a.setting("tolerance", doc.deform.tolerance);
    return {.solve = doc.deform.live && doc.has_constraints()};
}

CommandEffects set_constraints(const Args& a, const Mesh&, Document& doc) {
    doc.deform.hard = a.boolean("hard", doc.deform.hard);
    doc.deform.handle_as_boundary = a.boolean("handle_as_boundary", doc.deform.handle_as_boundary);
    doc.deform.live = a.boolean("live", doc.deform.live);
    return {.solve = doc.deform.live && doc.has_constraints()};
}

CommandEffects update(const Args& a, const Mesh&, Document& doc) {
    if (!doc.has_constraints())
        a.fail("no anchor to solve for (add one first)");
    return {.solve = true};
}

CommandEffects reset(const Args&, const Mesh&, Document& doc) {
    doc.anchors.clear();
    doc.groups.clear();
    doc.membrane_fixed.reset();
    return back_to_rest_pose(doc);
}

std::vector<int> merged(std::vector<int> a, const std::vector<int>& b) {
    a.insert(a.end(), b.begin(), b.end());
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    return a;
}

CommandEffects roi_paint(const Args& a, const Mesh&, Document& doc) {
    const std::vector<int> ids = a.vertices("vertices");
    if (a.boolean("erase", false)) {
        std::vector<int> keep;
        std::vector<int> sorted = ids;
        std::sort(sorted.begin(), sorted.end());
        for (const int v : doc.roi) {
            if (!std::binary_search(sorted.begin(), sorted.end(), v))
                keep.push_back(v);
        }
        doc.roi = std::move(keep);
    } else {
        doc.roi = merged(doc.roi, ids);
    }
    return {.solve = doc.deform.live && doc.has_constraints()};
}

CommandEffects roi_set(const Args& a, const Mesh&, Document& doc) {
    doc.roi = merged({}, a.vertices("vertices"));
    return {.solve = doc.deform.live && doc.has_constraints()};
}

CommandEffects clear_roi(const Args&, const Mesh&, Document& doc) {
    doc.roi.clear();
    return {.solve = doc.deform.live && doc.has_constraints()};
}

CommandEffects paint_function(const Args& a, const Mesh& mesh, Document& doc) {
    const std::vector<int> ids = a.vertices("vertices");
    const double value = a.number("value");
    auto values = std::make_shared<VectorXd>(
        doc.function_values ? *doc.function_values
                            : VectorXd::Constant(mesh.num_vertices(), std::nan("")));
    for (const int v : ids)
        (*values)[v] = value;
    doc.function_values = std::move(values);
    return {.field = doc.field.kind == FieldKind::Function};
}

CommandEffects clear_function(const Args&, const Mesh&, Document& doc) {
    doc.function_values.reset();
    return {.field = doc.field.kind == FieldKind::Function};
}

CommandEffects membrane(const Args& a, const Mesh& mesh, Document& doc) {
    const int count = a.integer("count", 100);
    if (count < 1)
        a.fail("\"count\" must be at least 1");
    // The sampler takes an unsigned seed: a negative one would wrap to another seed.
    if (a.integer("seed", 1) < 0)
        a.fail("\"seed\" must not be negative");
    if (a.has("center")) {
        a.vertex("center");
        if (!(a.number("radius") > 0))
            a.fail("\"radius\" must be positive");
    }
    // The engine's rule (a component with one fixed vertex would collapse onto it): refused
    // here, so nothing is recorded and every door (editor, replay, lap) says the same.
    if (const std::string refusal = membrane_command_refusal(mesh, doc, a.command());
        !refusal.empty())
        a.fail(refusal);
    return {.membrane = true};
}

CommandEffects parameterize(const Args& a, const Mesh&, Document& doc) {
    const ParameterizationMethod method = a.choice("method", parameterization_method_names());
    if (a.has("vertex"))
        a.vertex("vertex");
    if (a.has("edge")) {
        const std::vector<int> e = a.vertices("edge");
        if (e.size() != 2)
            a.fail("\"edge\" must be [v1, v2]");
        // As `lap -param_edge`: the cut edge belongs to the square cut only.
        if (method != ParameterizationMethod::SquareCut)
            a.fail("\"edge\" is for the square_cut method");
    }
    if (a.has("boundary"))
        a.choice("boundary", boundary_shape_names());
    return {.parameterize = true, .field = doc.field.kind == FieldKind::Distortion};
}

CommandEffects show_field(const Args& a, const Mesh& mesh, Document& doc) {
    FieldSettings& f = doc.field;
    const FieldSettings before = f;
    f.kind = a.choice("field", field_kind_names());
    f.eigen_index = a.integer("index", f.eigen_index);
    if (f.eigen_index < 0 || f.eigen_index >= mesh.num_vertices()) {
        a.fail("\"index\" must be in [0, " + std::to_string(mesh.num_vertices()) +
               ") (the mesh's vertex count), got " + std::to_string(f.eigen_index));
    }
    if (a.has("colormap"))
        f.colormap = a.choice("colormap", colormap_names());
    if (a.has("range"))
        f.range = a.choice("range", range_mode_names());
    f.percentile = a.number("percentile", f.percentile);
    if (f.percentile < 0 || f.percentile >= 50)
        a.fail("\"percentile\" must be in [0, 50)");
    f.min = a.number("min", f.min);
    f.max = a.number("max", f.max);
    if (f.range == RangeMode::Manual && !(f.min < f.max))
        a.fail("\"min\" must be below \"max\"");
    f.interpolate = a.boolean("interpolate", f.interpolate);
    // Colormap and range are display settings: only what the values depend on recomputes them
    // (50 eigenpairs take seconds). A field still being computed lands on this state too.
    const bool data_changed =
        f.kind != before.kind ||
        (f.kind == FieldKind::Eigenvector && f.eigen_index != before.eigen_index) ||
        (f.kind == FieldKind::Function && f.interpolate != before.interpolate);
    return {.field = data_changed};
}

CommandEffects set_view(const Args& a, const Mesh&, Document& doc) {
    ViewSettings& v = doc.view;
    if (a.has("mode"))
        v.uv_view = a.choice("mode", NameTable<bool>{{false, "3d"}, {true, "uv"}});
    v.checker = a.boolean("checker", v.checker);
    v.wireframe = a.boolean("wireframe", v.wireframe);
    if (a.has("shading"))
        v.flat = a.choice("shading", NameTable<bool>{{false, "smooth"}, {true, "flat"}});
    return {};
}

CommandEffects camera(const Args& a, const Mesh&, Document& doc) {
    CameraState& c = doc.camera;
    // Orientation alone keeps the automatic framing; a target or distance fixes the view.
    if (a.has("target") || a.has("distance"))
        c.fitted = true;
    if (a.has("target"))
        c.target = a.point("target");
    c.distance = a.number("distance", c.distance);
    if (!(c.distance > 0))
        a.fail("\"distance\" must be positive");
    c.yaw = a.number("yaw", c.yaw);
    c.pitch = a.number("pitch", c.pitch);
    c.roll = a.number("roll", c.roll);
    c.fov = a.number("fov", c.fov);
    if (!(c.fov > 1 && c.fov < 179))
        a.fail("\"fov\" must be in (1, 179) degrees");
    return {};
}

CommandEffects screenshot(const Args& a, const Mesh&, Document&) {
    const std::string name = a.text("name");
    // "." names the folder itself; a NUL would cut the name short where the file is made.
    if (name.empty() || name == "." || name.find('/') != std::string::npos ||
        name.find("..") != std::string::npos || name.find('\0') != std::string::npos ||
        name.find('\\') != std::string::npos || name.size() > 255) {
        a.fail(
            "\"name\" must be a plain file name (no '/', '\\', \"..\" or NUL, not \".\", at "
            "most 255 bytes)");
    }
    // An earlier screenshot of the session drawn to this one's left (replay checks it exists).
    if (a.has("beside")) {
        const std::string beside = a.text("beside");
        if (beside.empty() || beside == "." || beside.find('/') != std::string::npos ||
            beside.find("..") != std::string::npos || beside.find('\0') != std::string::npos ||
            beside.find('\\') != std::string::npos || beside == name) {
            a.fail("\"beside\" must name an earlier screenshot of the session");
        }
    }
    for (const char* key : {"width", "height"}) {
        if (a.has(key) && (a.integer(key) < 16 || a.integer(key) > 8192)) {
            a.fail(std::string("\"") + key + "\" must be in [16, 8192]");
        }
    }
    return {.screenshot = true};
}

// ---- groups and the selection (region handles) ---------------------------------------------
// Kept in one block: the rest of this file is shared with the settings and method parsing.

//! `key`'s vertex ids, checked in range and without duplicates; `allow_empty` for selections.
std::vector<int> distinct_vertices(const Args& a, const char* key, bool allow_empty) {
    const std::vector<int> ids = a.vertices(key);
    if (ids.empty() && !allow_empty)
        a.fail(std::string("\"") + key + "\" must not be empty");
    std::vector<int> sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
    if (dup != sorted.end())
        a.fail(std::string("\"") + key + "\": vertex " + std::to_string(*dup) + " is listed twice");
    return ids;
}

//! The index into doc.groups of the group named by the "group" argument.
int group_index(const Args& a, const Document& doc) {
    const int id = a.integer("group");
    const int i = doc.find_group(id);
    if (i < 0)
        a.fail("no group " + std::to_string(id));
    return i;
}

CommandEffects add_group(const Args& a, const Mesh&, Document& doc) {
    const std::vector<int> ids = distinct_vertices(a, "vertices", false);
    for (const int v : ids) {
        if (doc.find_anchor(v) >= 0)
            a.fail("vertex " + std::to_string(v) + " is already anchored");
        if (const int g = doc.group_of(v); g >= 0)
            a.fail("vertex " + std::to_string(v) + " is in group " +
                   std::to_string(doc.groups[g].id));
    }
    Group g;
    g.id = doc.next_group_id;
    g.kind = a.choice("kind", anchor_kind_names());
    g.name = a.text("name",
                    (g.kind == AnchorKind::Handle ? "handle " : "fixed ") + std::to_string(g.id));
    g.vertices = ids;
    g.colour = default_group_colour(g.id, g.kind);
    doc.groups.push_back(std::move(g));
    ++doc.next_group_id;
    return {.solve = doc.deform.live};
}

//! A 3-vector argument, or a number for all three components (the uniform scale).
Vector3d scale_argument(const Args& a) {
    const json& s = a.raw("scale");
    if (s.is_number()) {
        const double k = a.number("scale");
        return Vector3d::Constant(k);
    }
    if (!s.is_array())
        a.fail("\"scale\" must be a number or [sx, sy, sz]");
    return a.point("scale");
}

CommandEffects transform_group(const Args& a, const Mesh& mesh, Document& doc) {
    const int i = group_index(a, doc);
    Group& g = doc.groups[i];
    const bool parts = a.has("translate") || a.has("rotate") || a.has("scale") || a.has("pivot");
    if (a.has("matrix")) {
        if (parts)
            a.fail("give either \"matrix\" or translate/rotate/scale/pivot, not both");
        const json& m = a.raw("matrix");
        if (!m.is_array() || m.size() != 3)
            a.fail("\"matrix\" must be three rows [a0, a1, a2, c]");
        Affine34d A;
        for (int r = 0; r < 3; ++r) {
            if (!m[r].is_array() || m[r].size() != 4)
                a.fail("\"matrix\" row " + std::to_string(r) + " must hold four numbers");
            for (int c = 0; c < 4; ++c) {
                if (!m[r][c].is_number() || !std::isfinite(m[r][c].get<double>()))
                    a.fail("\"matrix\" must hold finite numbers");
                A(r, c) = m[r][c].get<double>();
            }
        }
        g.affine = A;
        return {.solve = doc.deform.live};
    }
    if (!parts)
        a.fail("missing \"matrix\" or one of translate, rotate, scale");
    const Vector3d translate = a.has("translate") ? a.point("translate") : Vector3d::Zero();
    Vector3d axis = Vector3d::UnitZ();
    double degrees = 0;
    if (a.has("rotate")) {
        const json& r = a.raw("rotate");
        if (!r.is_object())
            a.fail("\"rotate\" must be {\"axis\": [x, y, z], \"degrees\": d}");
        json sub = r;
        sub["type"] = a.type() + ": \"rotate\"";
        const Args ra(sub, mesh);
        axis = ra.point("axis");
        degrees = ra.number("degrees");
        ra.reject_unused();
        if (!(axis.norm() > 1e-12))
            a.fail("\"rotate\": the axis must not be zero");
    }
    const Vector3d scale = a.has("scale") ? scale_argument(a) : Vector3d::Ones();
    if ((scale.array() == 0).any())
        a.fail("\"scale\" must not be zero");
    const Vector3d pivot =
        a.has("pivot") ? a.point("pivot") : group_rest_centroid(g, document_rest(doc, mesh));
    g.affine = compose_affine(translate, axis, degrees, scale, pivot);
    return {.solve = doc.deform.live};
}

CommandEffects remove_group(const Args& a, const Mesh&, Document& doc) {
    doc.groups.erase(doc.groups.begin() + group_index(a, doc));
    if (!doc.has_constraints())
        return back_to_rest_pose(doc);
    return {.solve = doc.deform.live};
}

//! Display attributes and the kind of a group (rename, recolour, show or hide, switch kind).
CommandEffects set_group(const Args& a, const Mesh&, Document& doc) {
    Group& g = doc.groups[group_index(a, doc)];
    g.name = a.text("name", g.name);
    if (a.has("colour")) {
        const Vector3d c = a.point("colour");
        if ((c.array() < 0).any() || (c.array() > 1).any())
            a.fail("\"colour\" components must be in [0, 1]");
        g.colour = c.cast<float>();
    }
    g.shown = a.boolean("shown", g.shown);
    const AnchorKind kind = a.has("kind") ? a.choice("kind", anchor_kind_names()) : g.kind;
    const bool changed = kind != g.kind;
    g.kind = kind;
    return {.solve = changed && doc.deform.live};
}

//! Switch a single anchor between handle and fixed.
CommandEffects set_anchor(const Args& a, const Mesh&, Document& doc) {
    const int v = a.vertex("vertex");
    const int i = doc.find_anchor(v);
    if (i < 0)
        a.fail("vertex " + std::to_string(v) + " is not anchored");
    const AnchorKind kind = a.choice("kind", anchor_kind_names());
    const bool changed = kind != doc.anchors[i].kind;
    doc.anchors[i].kind = kind;
    return {.solve = changed && doc.deform.live};
}

//! Move several anchors at once (one step, one solve): a drag of selected handles, where every
//! one moves by the same offset, or any set of targets.
CommandEffects move_anchors(const Args& a, const Mesh&, Document& doc) {
    const std::vector<int> ids = distinct_vertices(a, "vertices", false);
    const json& positions = a.raw("positions");
    if (!positions.is_array() || positions.size() != ids.size()) {
        a.fail("\"positions\" must hold one [x, y, z] per vertex (" + std::to_string(ids.size()) +
               ")");
    }
    for (size_t k = 0; k < ids.size(); ++k) {
        const int i = doc.find_anchor(ids[k]);
        if (i < 0)
            a.fail("vertex " + std::to_string(ids[k]) + " is not anchored");
        doc.anchors[i].target = a.point(positions[k], "\"positions\"[" + std::to_string(k) + "]");
    }
    return {.solve = doc.deform.live};
}

CommandEffects select(const Args& a, const Mesh&, Document& doc) {
    std::vector<int> ids = distinct_vertices(a, "vertices", true);
    std::sort(ids.begin(), ids.end());
    doc.selection = std::move(ids);
    return {};
}

// ---- end of the group block ------------------------------------------------------------------

const std::vector<std::pair<std::string, Handler>>& handlers() {
    static const std::vector<std::pair<std::string, Handler>> table = {
        {"add_anchor", add_anchor},
        {"move_anchor", move_anchor},
        {"remove_anchor", remove_anchor},
        {"clear_anchors", clear_anchors},
        {"set_weights", set_weights},
        {"set_anchor_weight", set_anchor_weight},
        {"set_method", set_method},
        {"set_constraints", set_constraints},
        {"update", update},
        {"reset", reset},
        {"roi_set", roi_set},
        {"roi_paint", roi_paint},
        {"clear_roi", clear_roi},
        {"paint_function", paint_function},
        {"clear_function", clear_function},
        {"membrane", membrane},
        {"parameterize", parameterize},
        {"show_field", show_field},
        {"set_view", set_view},
        {"camera", camera},
        {"screenshot", screenshot},
        // groups and the selection
        {"add_group", add_group},
        {"transform_group", transform_group},
        {"remove_group", remove_group},
        {"set_group", set_group},
        {"set_anchor", set_anchor},
        {"move_anchors", move_anchors},
        {"select", select},
        {"apply_shape_as_rest", apply_shape_as_rest},
    };
    return table;
}

}  // namespace

const std::vector<std::string>& command_types() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const auto& [name, _] : handlers())
            n.push_back(name);
        return n;
    }();
    return names;
}

CommandEffects apply_command(const Mesh& mesh, const Command& command, Document& doc) {
    if (!command.is_object() || !command.contains("type") || !command["type"].is_string()) {
        throw InvalidInputException("apply_command: a command must be an object with a \"type\"");
    }
    const std::string type = command["type"].get<std::string>();
    const auto& table = handlers();
    const auto it =
        std::find_if(table.begin(), table.end(), [&](const auto& h) { return h.first == type; });
    if (it == table.end()) {
        throw InvalidInputException("apply_command: unknown command type \"" + type + "\"");
    }
    Document next = doc;  // applied to a copy: a bad argument leaves `doc` untouched
    const Args args(command, mesh);
    if (args.has("failed") && !command["failed"].is_string())
        args.fail("\"failed\" must be a string (the reason the command's work failed)");
    const CommandEffects effects = it->second(args, mesh, next);
    args.reject_unused();
    doc = std::move(next);
    return effects;
}

std::vector<std::string> unshown_requests(const Document& doc) {
    std::vector<std::string> out;
    if (doc.field.kind == FieldKind::Distortion && !doc.uv)
        out.push_back(
            "the distortion field has no values until a parameterization runs "
            "(parameterize first)");
    if (doc.field.kind == FieldKind::Function && !doc.function_values)
        out.push_back(
            "the function field has no values until some are painted "
            "(paint_function first)");
    if (doc.view.uv_view && !doc.uv)
        out.push_back(
            "the uv view shows the 3D view until a parameterization runs "
            "(parameterize first)");
    return out;
}

// settings_to_json and settings_from_json: engine/edit/deform_options.cpp, from the table.

json camera_to_json(const CameraState& c) {
    return {{"target", {c.target.x(), c.target.y(), c.target.z()}},
            {"distance", c.distance},
            {"yaw", c.yaw},
            {"pitch", c.pitch},
            {"roll", c.roll},
            {"fov", c.fov}};
}

CameraState camera_from_json(const json& j) {
    Document doc;
    json c = j;
    if (!c.is_object())
        throw InvalidInputException("camera: must be an object");
    c["type"] = "camera";
    const Mesh none;
    camera(Args(c, none), none, doc);
    return doc.camera;
}

}  // namespace lapedit
