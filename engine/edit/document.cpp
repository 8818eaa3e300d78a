#include "engine/edit/document.h"

namespace lapedit {

const NameTable<AnchorKind>& anchor_kind_names() {
    static const NameTable<AnchorKind> table = {{AnchorKind::Handle, "handle"},
                                                {AnchorKind::Fixed, "fixed"}};
    return table;
}

const NameTable<FieldKind>& field_kind_names() {
    static const NameTable<FieldKind> table = {
        {FieldKind::None, "none"},
        {FieldKind::MeanCurvature, "mean_curvature"},
        {FieldKind::NaiveCurvature, "naive_curvature"},
        {FieldKind::Function, "function"},
        {FieldKind::Eigenvector, "eigenvector"},
        {FieldKind::Distortion, "distortion"},
        {FieldKind::SignedMeanCurvature, "signed_mean_curvature"}};
    return table;
}

const char* to_string(FieldKind kind) {
    return name_in(field_kind_names(), kind);
}

FieldKind parse_field_kind(const std::string& name) {
    return parse_name(field_kind_names(), name, __func__, "field");
}

const NameTable<RangeMode>& range_mode_names() {
    static const NameTable<RangeMode> table = {{RangeMode::Auto, "auto"},
                                               {RangeMode::Percentile, "percentile"},
                                               {RangeMode::Manual, "manual"}};
    return table;
}

std::optional<Colormap> default_colormap(FieldKind kind) {
    if (kind == FieldKind::SignedMeanCurvature)
        return Colormap::Coolwarm;
    return std::nullopt;
}

FieldSettings with_field_kind(FieldSettings f, FieldKind kind) {
    if (kind != f.kind) {
        f.kind = kind;
        if (const std::optional<Colormap> c = default_colormap(kind))
            f.colormap = *c;
    }
    return f;
}

int Document::find_anchor(int vertex) const {
    for (size_t i = 0; i < anchors.size(); ++i) {
        if (anchors[i].vertex == vertex)
            return static_cast<int>(i);
    }
    return -1;
}

}  // namespace lapedit
