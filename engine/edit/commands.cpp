#include "engine/edit/commands.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "engine/edit/deformers.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/groups.h"
#include "engine/edit/jobs/jobs.h"
#include "engine/geometry/core/exceptions.h"

namespace lapedit {

using nlohmann::json;

namespace {

// ---- applying a command: the checks that need the mesh or the document ---------------------

//! Messages that name the command type, as command_from_json's do.
class Context {
public:
    Context(const Command& command, const Mesh& mesh) : type_(command_type(command)), mesh_(mesh) {}
    [[noreturn]] void fail(const std::string& what) const {
        throw InvalidInputException(type_ + ": " + what);
    }
    int vertex(int v, const char* key) const {
        if (v < 0 || v >= mesh_.num_vertices()) {
            fail(std::string("\"") + key + "\": vertex " + std::to_string(v) +
                 " is out of range (the mesh has " + std::to_string(mesh_.num_vertices()) +
                 " vertices)");
        }
        return v;
    }
    const std::vector<int>& vertices(const std::vector<int>& ids, const char* key) const {
        for (const int v : ids)
            vertex(v, key);
        return ids;
    }
    const std::string& type() const { return type_; }

private:
    const std::string& type_;
    const Mesh& mesh_;
};

Vector3d rest_or_current(const Mesh& mesh, const Document& doc, int v) {
    const MatrixXd& V = doc.positions ? *doc.positions : mesh.positions();
    return V.row(v).transpose();
}

CommandEffects run(const Context& a, const AddAnchorCommand& c, const Mesh& mesh, Document& doc) {
    const int v = a.vertex(c.vertex, "vertex");
    if (doc.find_anchor(v) >= 0)
        a.fail("vertex " + std::to_string(v) + " is already anchored");
    if (doc.group_of(v) >= 0)
        a.fail("vertex " + std::to_string(v) + " is in group " +
               std::to_string(doc.groups[doc.group_of(v)].id));
    Anchor anchor;
    anchor.vertex = v;
    anchor.kind = c.kind.value;
    anchor.target = c.position ? to_vector(*c.position) : rest_or_current(mesh, doc, v);
    doc.anchors.push_back(anchor);
    return {.solve = doc.deform.live};
}

//! The index into doc.anchors of the anchor on `vertex`.
int anchor_index(const Context& a, int vertex, const Document& doc) {
    const int v = a.vertex(vertex, "vertex");
    const int i = doc.find_anchor(v);
    if (i < 0)
        a.fail("vertex " + std::to_string(v) + " is not anchored");
    return i;
}

CommandEffects run(const Context& a, const MoveAnchorCommand& c, const Mesh&, Document& doc) {
    doc.anchors[anchor_index(a, c.vertex, doc)].target = to_vector(c.position);
    return {.solve = doc.deform.live};
}

//! Without anchors the document shows its rest pose (docs/editor.md, "Clearing anchors"): a
//! shape kept with no anchor holding it would jump back the moment the next one is added.
CommandEffects back_to_rest_pose(Document& doc) {
    doc.positions = doc.rest_positions;
    doc.normals = doc.rest_normals;
    return {.reset_positions = true, .field = doc.field.kind != FieldKind::None};
}

CommandEffects run(const Context& a, const RemoveAnchorCommand& c, const Mesh&, Document& doc) {
    doc.anchors.erase(doc.anchors.begin() + anchor_index(a, c.vertex, doc));
    if (!doc.has_constraints())
        return back_to_rest_pose(doc);
    return {.solve = doc.deform.live};
}

CommandEffects run(const Context&, const ClearAnchorsCommand&, const Mesh&, Document& doc) {
    doc.anchors.clear();
    // Groups still hold the shape: solve for them rather than jump back to the rest pose.
    if (!doc.groups.empty())
        return {.solve = doc.deform.live};
    return back_to_rest_pose(doc);
}

CommandEffects run(const Context&, const ApplyShapeAsRestCommand&, const Mesh& mesh,
                   Document& doc) {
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

//! Every settings command: each argument sets its row's member of DeformSettings.
CommandEffects run(const Context&, const SettingsCommand& c, const Mesh&, Document& doc) {
    DeformSettings next = doc.deform;
    bool field = false;
    for (const SettingArgument& a : c.arguments) {
        const DeformOption& o = deform_option(a.option);
        o.set(next, option_value(a.value));
        field = field || o.field_reads;
    }
    doc.deform = next;
    return {.solve = doc.deform.live && doc.has_constraints(), .field = field};
}

CommandEffects run(const Context& a, const UpdateCommand&, const Mesh&, Document& doc) {
    if (!doc.has_constraints())
        a.fail("no anchor to solve for (add one first)");
    return {.solve = true};
}

CommandEffects run(const Context&, const ResetCommand&, const Mesh&, Document& doc) {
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

CommandEffects run(const Context& a, const RoiPaintCommand& c, const Mesh&, Document& doc) {
    const std::vector<int>& ids = a.vertices(c.vertices, "vertices");
    if (c.erase.value_or(false)) {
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

CommandEffects run(const Context& a, const RoiSetCommand& c, const Mesh&, Document& doc) {
    doc.roi = merged({}, a.vertices(c.vertices, "vertices"));
    return {.solve = doc.deform.live && doc.has_constraints()};
}

CommandEffects run(const Context&, const ClearRoiCommand&, const Mesh&, Document& doc) {
    doc.roi.clear();
    return {.solve = doc.deform.live && doc.has_constraints()};
}

CommandEffects run(const Context& a, const PaintFunctionCommand& c, const Mesh& mesh,
                   Document& doc) {
    const std::vector<int>& ids = a.vertices(c.vertices, "vertices");
    auto values = std::make_shared<VectorXd>(
        doc.function_values ? *doc.function_values
                            : VectorXd::Constant(mesh.num_vertices(), std::nan("")));
    for (const int v : ids)
        (*values)[v] = c.value.value;
    doc.function_values = std::move(values);
    // The strokes show as they are painted: another field (or none) gives way to the painted
    // values, raw (the unpainted vertices in the unknown colour) until the person asks for
    // the interpolation.
    if (doc.field.kind != FieldKind::Function) {
        doc.field.kind = FieldKind::Function;
        doc.field.interpolate = false;
    }
    return {.field = true};
}

CommandEffects run(const Context&, const ClearFunctionCommand&, const Mesh&, Document& doc) {
    doc.function_values.reset();
    return {.field = doc.field.kind == FieldKind::Function};
}

CommandEffects run(const Context& a, const MembraneCommand& c, const Mesh& mesh, Document& doc) {
    if (c.center)
        a.vertex(*c.center, "center");
    // The engine's rule (a component with one fixed vertex would collapse onto it): refused
    // here, so nothing is recorded and every door (editor, replay, lap) says the same.
    if (const std::string refusal = membrane_command_refusal(mesh, doc, c); !refusal.empty())
        a.fail(refusal);
    return {.membrane = true};
}

CommandEffects run(const Context& a, const ParameterizeCommand& c, const Mesh&, Document& doc) {
    if (c.vertex)
        a.vertex(*c.vertex, "vertex");
    if (c.edge)
        a.vertices(*c.edge, "edge");
    return {.parameterize = true, .field = doc.field.kind == FieldKind::Distortion};
}

CommandEffects run(const Context& a, const ShowFieldCommand& c, const Mesh& mesh, Document& doc) {
    FieldSettings& f = doc.field;
    const FieldSettings before = f;
    // A signed field starts with its diverging colormap unless the command names one.
    f = with_field_kind(f, c.field.value);
    f.eigen_index = c.index.value_or(f.eigen_index);
    if (f.eigen_index < 0 || f.eigen_index >= mesh.num_vertices()) {
        a.fail("\"index\" must be in [0, " + std::to_string(mesh.num_vertices()) +
               ") (the mesh's vertex count), got " + std::to_string(f.eigen_index));
    }
    if (c.colormap)
        f.colormap = c.colormap->value;
    if (c.range)
        f.range = c.range->value;
    if (c.percentile)
        f.percentile = c.percentile->value;
    if (c.min)
        f.min = c.min->value;
    if (c.max)
        f.max = c.max->value;
    if (f.range == RangeMode::Manual && !(f.min < f.max))
        a.fail("\"min\" must be below \"max\"");
    f.interpolate = c.interpolate.value_or(f.interpolate);
    // Colormap and range are display settings: only what the values depend on recomputes them
    // (50 eigenpairs take seconds). A field still being computed lands on this state too.
    const bool data_changed =
        f.kind != before.kind ||
        (f.kind == FieldKind::Eigenvector && f.eigen_index != before.eigen_index) ||
        (f.kind == FieldKind::Function && f.interpolate != before.interpolate);
    return {.field = data_changed};
}

CommandEffects run(const Context&, const SetViewCommand& c, const Mesh&, Document& doc) {
    ViewSettings& v = doc.view;
    if (c.mode)
        v.uv_view = c.mode->value;
    v.checker = c.checker.value_or(v.checker);
    v.wireframe = c.wireframe.value_or(v.wireframe);
    if (c.shading)
        v.flat = c.shading->value;
    return {};
}

CommandEffects run(const Context&, const CameraCommand& c, const Mesh&, Document& doc) {
    apply_camera(c, doc.camera);
    return {};
}

CommandEffects run(const Context&, const ScreenshotCommand&, const Mesh&, Document&) {
    return {.screenshot = true};
}

// ---- groups and the selection (region handles) ---------------------------------------------

//! The index into doc.groups of the group numbered `id`.
int group_index(const Context& a, int id, const Document& doc) {
    const int i = doc.find_group(id);
    if (i < 0)
        a.fail("no group " + std::to_string(id));
    return i;
}

CommandEffects run(const Context& a, const AddGroupCommand& c, const Mesh& mesh, Document& doc) {
    for (const int v : a.vertices(c.vertices, "vertices")) {
        if (doc.find_anchor(v) >= 0)
            a.fail("vertex " + std::to_string(v) + " is already anchored");
        if (const int g = doc.group_of(v); g >= 0)
            a.fail("vertex " + std::to_string(v) + " is in group " +
                   std::to_string(doc.groups[g].id));
    }
    Group g;
    g.id = doc.next_group_id;
    g.kind = c.kind.value;
    g.name = c.name.value_or((g.kind == AnchorKind::Handle ? "handle " : "fixed ") +
                             std::to_string(g.id));
    g.vertices = c.vertices;
    g.colour = default_group_colour(g.id, g.kind);
    // The group's rest is the rest pose; on a deformed shape it starts where its vertices are
    // (the best affine fit), so making it does not move the mesh.
    std::optional<Affine34d> fitted;
    if (c.matrix) {
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 4; ++k)
                g.affine(r, k) = (*c.matrix)[r][k].value;
        }
    } else if (doc.positions && doc.positions != doc.rest_positions) {
        fitted = fit_affine(document_rest(doc, mesh), *doc.positions, g.vertices);
        g.affine = *fitted;
    }
    doc.groups.push_back(std::move(g));
    ++doc.next_group_id;
    return {.solve = doc.deform.live, .group_start = fitted};
}

CommandEffects run(const Context& a, const TransformGroupCommand& c, const Mesh& mesh,
                   Document& doc) {
    Group& g = doc.groups[group_index(a, c.group, doc)];
    if (c.matrix) {
        Affine34d A;
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 4; ++k)
                A(r, k) = (*c.matrix)[r][k].value;
        }
        g.affine = A;
        return {.solve = doc.deform.live};
    }
    const Vector3d translate = c.translate ? to_vector(*c.translate) : Vector3d::Zero();
    const Vector3d axis = c.rotate ? to_vector(c.rotate->axis) : Vector3d::UnitZ();
    const double degrees = c.rotate ? c.rotate->degrees.value : 0.0;
    Vector3d scale = Vector3d::Ones();
    if (c.scale) {
        if (const Real* k = std::get_if<Real>(&*c.scale))
            scale = Vector3d::Constant(k->value);
        else
            scale = to_vector(std::get<Point>(*c.scale));
    }
    const Vector3d pivot =
        c.pivot ? to_vector(*c.pivot) : group_rest_centroid(g, document_rest(doc, mesh));
    g.affine = compose_affine(translate, axis, degrees, scale, pivot);
    return {.solve = doc.deform.live};
}

CommandEffects run(const Context& a, const RemoveGroupCommand& c, const Mesh&, Document& doc) {
    doc.groups.erase(doc.groups.begin() + group_index(a, c.group, doc));
    if (!doc.has_constraints())
        return back_to_rest_pose(doc);
    return {.solve = doc.deform.live};
}

//! Display attributes and the kind of a group (rename, recolour, show or hide, switch kind).
CommandEffects run(const Context& a, const SetGroupCommand& c, const Mesh&, Document& doc) {
    Group& g = doc.groups[group_index(a, c.group, doc)];
    g.name = c.name.value_or(g.name);
    if (c.colour)
        g.colour = to_vector(*c.colour).cast<float>();
    g.shown = c.shown.value_or(g.shown);
    const AnchorKind kind = c.kind ? c.kind->value : g.kind;
    const bool changed = kind != g.kind;
    g.kind = kind;
    return {.solve = changed && doc.deform.live};
}

//! Switch a single anchor between handle and fixed.
CommandEffects run(const Context& a, const SetAnchorCommand& c, const Mesh&, Document& doc) {
    Anchor& anchor = doc.anchors[anchor_index(a, c.vertex, doc)];
    const bool changed = c.kind.value != anchor.kind;
    anchor.kind = c.kind.value;
    return {.solve = changed && doc.deform.live};
}

//! Move several anchors at once (one step, one solve): a drag of selected handles, where every
//! one moves by the same offset, or any set of targets.
CommandEffects run(const Context& a, const MoveAnchorsCommand& c, const Mesh&, Document& doc) {
    const std::vector<int>& ids = a.vertices(c.vertices, "vertices");
    for (size_t k = 0; k < ids.size(); ++k) {
        const int i = doc.find_anchor(ids[k]);
        if (i < 0)
            a.fail("vertex " + std::to_string(ids[k]) + " is not anchored");
        doc.anchors[i].target = to_vector(c.positions[k]);
    }
    return {.solve = doc.deform.live};
}

CommandEffects run(const Context& a, const SelectCommand& c, const Mesh&, Document& doc) {
    std::vector<int> ids = a.vertices(c.vertices, "vertices");
    std::sort(ids.begin(), ids.end());
    doc.selection = std::move(ids);
    return {};
}

}  // namespace

CommandEffects apply_command(const Mesh& mesh, const Command& command, Document& doc) {
    check_command(command);  // what reading its JSON would have refused
    Document next = doc;     // applied to a copy: a bad argument leaves `doc` untouched
    const Context context(command, mesh);
    const CommandEffects effects =
        std::visit([&](const auto& c) { return run(context, c, mesh, next); }, command);
    doc = std::move(next);
    return effects;
}

CommandEffects apply_command(const Mesh& mesh, const nlohmann::json& command, Document& doc) {
    return apply_command(mesh, command_from_json(command), doc);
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
    json j = command_to_json(camera_command(c));
    j.erase("type");
    return j;
}

}  // namespace lapedit
