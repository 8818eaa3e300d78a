// The side panel's layout: at its default width every word of every panel is drawn whole (no
// glyph clipped by the window or by a widget, none left out past the edge), in plain and busy
// documents with every section open; its width follows a drag of its edge within bounds; and
// the Groups and Fields controls keep their place whatever the state (the selection's conflict
// line, an eigen-solve finishing).
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "engine/edit/editor.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "tests/unit/imgui_support.h"
#include "ui/editor_ui.h"
#include "ui/panels/group_commands.h"
#include "ui/panels/panel_commands.h"
#include "ui/panels/panels.h"

namespace lapedit::ui {
namespace {

const char* const kSections[] = {"Deformation",       "Weights",  "Groups",           "Fields",
                                 "Function painting", "Membrane", "Parameterization", "Info"};

EditorView view_of(const Editor& editor) {
    EditorView view(editor);
    view.bbox_diagonal = 2.0;
    const Mesh* mesh = &editor.rest();
    view.geodesic_disk = [mesh](int v, double r) { return geodesic_region(*mesh, v, r).inside; };
    view.mesh_path = "/meshes/sphere.off";
    return view;
}

CommandJson anchor(int vertex, const char* kind) {
    return {{"type", "add_anchor"}, {"vertex", vertex}, {"kind", kind}};
}

//! A document with something in every panel: anchors (one selected), ARAP with its energies,
//! a painted function, two groups (the first active), a selection holding an anchored vertex
//! (the conflict line), a parameterization (its histograms), an eigenvector with its spectrum.
void make_busy(Editor& e) {
    const auto run = [&](const CommandJson& c) {
        e.execute(c);
        e.finish();
    };
    run(anchor(0, "fixed"));
    run(anchor(40, "handle"));
    run({{"type", "set_method"}, {"method", "arap"}, {"iterations", 20}});
    run({{"type", "move_anchor"}, {"vertex", 40}, {"position", {0.2, 1.1, 0.3}}});
    run({{"type", "paint_function"}, {"vertices", {1, 2, 3}}, {"value", 1.0}});
    std::vector<int> a, b;
    for (int v = 100; v < 160; ++v)
        a.push_back(v);
    for (int v = 200; v < 260; ++v)
        b.push_back(v);
    run({{"type", "add_group"}, {"vertices", a}, {"kind", "handle"}});
    run({{"type", "add_group"}, {"vertices", b}, {"kind", "fixed"}});
    run({{"type", "select"}, {"vertices", {0, 300, 301}}});
    run({{"type", "parameterize"}, {"method", "harmonic"}, {"vertex", 0}});
    e.execute(show_field_command({.kind = FieldKind::Eigenvector, .eigen_index = 3}));
    e.finish();
    e.take_error();
}

//! A headless ImGui whose display is `width` wide and very tall, so the side panel never
//! scrolls and nothing is clipped from below.
class Panel {
public:
    explicit Panel(float display_width) {
        test::create_headless_imgui(display_width, 6000);
        ImGui::GetIO().BackendFlags |= ImGuiBackendFlags_HasMouseCursors;  // edge resizing
    }
    ~Panel() { ImGui::DestroyContext(); }
    Panel(const Panel&) = delete;
    Panel& operator=(const Panel&) = delete;

    void frame(const EditorView& view, UiState& ui, UiActions& out) {
        ImGui::NewFrame();
        side_panel(view, ui, out);
        ImGui::Render();
    }
    //! Every section open (their headers' state, as a click would set it).
    void open_all(const EditorView& view, UiState& ui, UiActions& out) {
        frame(view, ui, out);
        ImGuiWindow* w = ImGui::FindWindowByName("Panels");
        ASSERT_NE(w, nullptr);
        for (const char* s : kSections)
            w->StateStorage.SetInt(ImHashStr(s, 0, ImHashStr(s, 0, w->ID)), 1);
        for (int i = 0; i < 3; ++i)
            frame(view, ui, out);
    }
};

//! The glyphs of the side panel's draw list: those drawn whole inside their clip rectangle,
//! and those that stick out of it (cut by the scissor). A glyph cut on the CPU (a widget's own
//! clipping) or left out past the edge is not "whole", so fewer whole glyphs than in a wide
//! panel means words cut off.
struct Glyphs {
    int whole = 0;
    int sticking_out = 0;
    std::string where;  // the first few cut positions
    //! Whole glyphs by their line (the text's top) and x: the words drawn.
    std::map<int, std::map<float, char>> glyph_lines;
    std::map<int, std::string> lines() const {
        std::map<int, std::string> out;
        for (const auto& [y, row] : glyph_lines) {
            for (const auto& [x, c] : row)
                out[y] += c;
        }
        return out;
    }
};

Glyphs panel_glyphs() {
    Glyphs g;
    ImGuiWindow* w = ImGui::FindWindowByName("Panels");
    if (!w)
        return g;
    const ImDrawList* list = w->DrawList;
    const ImFont* font = ImGui::GetFont();
    std::map<std::pair<float, float>, const ImFontGlyph*> by_uv;
    for (const ImFontGlyph& glyph : font->Glyphs) {
        if (glyph.Visible)
            by_uv[{glyph.U0, glyph.V0}] = &glyph;
    }
    // The clip rectangle of each vertex (through the command whose indices use it).
    std::vector<ImVec4> clip(list->VtxBuffer.Size, ImVec4(0, 0, 0, 0));
    for (const ImDrawCmd& cmd : list->CmdBuffer) {
        for (unsigned i = 0; i < cmd.ElemCount; ++i)
            clip[cmd.VtxOffset + list->IdxBuffer[cmd.IdxOffset + i]] = cmd.ClipRect;
    }
    const auto& V = list->VtxBuffer;
    for (int i = 0; i + 3 < V.Size; ++i) {
        const auto it = by_uv.find({V[i].uv.x, V[i].uv.y});
        if (it == by_uv.end())
            continue;
        const ImFontGlyph& glyph = *it->second;
        if (V[i + 1].uv.x != glyph.U1 || V[i + 1].uv.y != glyph.V0 || V[i + 2].uv.x != glyph.U1 ||
            V[i + 2].uv.y != glyph.V1 || V[i + 3].uv.x != glyph.U0 || V[i + 3].uv.y != glyph.V1)
            continue;
        const ImVec2 lo = V[i].pos, hi = V[i + 2].pos;
        const ImVec4 c = clip[i];
        if (lo.x >= c.x - 0.5f && lo.y >= c.y - 0.5f && hi.x <= c.z + 0.5f && hi.y <= c.w + 0.5f) {
            ++g.whole;
            g.glyph_lines[int(std::lround(lo.y - glyph.Y0))][lo.x] =
                static_cast<char>(glyph.Codepoint < 128 ? glyph.Codepoint : '?');
        } else {
            if (++g.sticking_out <= 8)
                g.where += " '" + std::string(1, static_cast<char>(glyph.Codepoint)) + "' (" +
                           std::to_string(int(lo.x)) + ", " + std::to_string(int(lo.y)) + ")";
        }
        i += 3;
    }
    return g;
}

//! The glyph count of the side panel at `width` over the document of `editor`.
Glyphs glyphs_at(float width, const Editor& editor, const std::function<void(UiState&)>& setup) {
    Panel panel(std::max(width * 3.0f, 1400.0f));
    UiState ui;
    ui.panel_width = width;
    setup(ui);
    const EditorView view = view_of(editor);
    UiActions out;
    panel.open_all(view, ui, out);
    EXPECT_FLOAT_EQ(ui.panel_width, width);
    return panel_glyphs();
}

TEST(SidePanel, every_word_fits_at_the_default_width) {
    Editor plain(icosphere(3)), busy(icosphere(3));
    make_busy(busy);
    const struct {
        const char* name;
        const Editor* editor;
        std::function<void(UiState&)> setup;
    } cases[] = {
        {"plain", &plain, [](UiState&) {}},
        {"busy, select brush", &busy,
         [](UiState& ui) {
             ui.selected_vertex = 40;
             ui.active_group = 0;
             ui.tools.tool = Tool::Region;
             ui.tools.select_shape = SelectShape::Brush;
         }},
        {"busy, ROI brush", &busy,
         [](UiState& ui) {
             ui.selected_vertex = 0;
             ui.active_group = 1;
             ui.tools.tool = Tool::RoiBrush;
         }},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const Glyphs narrow = glyphs_at(kSidePanelWidth, *c.editor, c.setup);
        const Glyphs wide = glyphs_at(kSidePanelMaxWidth, *c.editor, c.setup);
        EXPECT_GT(wide.whole, 1500) << "the panels drew (nearly) nothing";
        if (c.editor == &busy) {
            std::string all;
            for (const auto& [y, line] : wide.lines())
                all += line + "\n";
            // The busy document's longest lines are there to be measured.
            for (const char* line : {"ARAPenergy:", "handle0(handle,60)", "lambda["})
                EXPECT_NE(all.find(line), std::string::npos) << line << " not drawn:\n" << all;
        }
        EXPECT_EQ(narrow.sticking_out, 0) << "glyphs cut by the panel's edge at" << narrow.where;
        EXPECT_EQ(wide.sticking_out, 0) << wide.where;
        std::string missing;
        std::multiset<std::string> drawn;
        for (const auto& [y, line] : narrow.lines())
            drawn.insert(line);
        for (const auto& [y, line] : wide.lines()) {
            if (const auto it = drawn.find(line); it != drawn.end())
                drawn.erase(it);
            else
                missing += "\n  wide: " + line;
        }
        for (const std::string& line : drawn)
            missing += "\n  narrow: " + line;
        EXPECT_EQ(narrow.whole, wide.whole)
            << "words drawn in a wide panel are cut or missing at the default width; lines "
               "that differ:"
            << missing;
    }
}

TEST(SidePanel, its_width_follows_a_drag_of_its_edge_within_bounds) {
    Editor editor(icosphere(2));
    const EditorView view = view_of(editor);
    Panel panel(1280);
    ImGui::GetIO().DisplaySize = ImVec2(1280, 800);
    UiState ui;
    UiActions out;
    panel.frame(view, ui, out);
    EXPECT_FLOAT_EQ(ui.panel_width, kSidePanelWidth);
    ImGuiIO& io = ImGui::GetIO();
    const auto drag = [&](float from_x, float to_x) {
        io.MousePos = ImVec2(from_x, 400);
        panel.frame(view, ui, out);
        panel.frame(view, ui, out);
        io.MouseDown[0] = true;
        panel.frame(view, ui, out);
        for (int i = 1; i <= 10; ++i) {
            io.MousePos = ImVec2(from_x + (to_x - from_x) * i / 10.0f, 400);
            panel.frame(view, ui, out);
        }
        io.MouseDown[0] = false;
        panel.frame(view, ui, out);
    };
    // The right edge, dragged 120 to the right: the panel is 120 wider.
    drag(kSidePanelWidth - 1, kSidePanelWidth + 119);
    EXPECT_NEAR(ui.panel_width, kSidePanelWidth + 120, 2.0);
    // Past the narrowest it stops there; past two thirds of the window too.
    drag(ui.panel_width - 1, 50);
    EXPECT_FLOAT_EQ(ui.panel_width, kSidePanelMinWidth);
    drag(ui.panel_width - 1, 1270);
    EXPECT_NEAR(ui.panel_width, 1280.0f * 2.0f / 3.0f, 1.0f);
    // A remembered width out of bounds comes back within them.
    ui.panel_width = 5.0f;
    panel.frame(view, ui, out);
    EXPECT_FLOAT_EQ(ui.panel_width, kSidePanelMinWidth);
    EXPECT_TRUE(out.commands.empty());
}

// ---- controls that keep their place -----------------------------------------------------------

//! Where each hoverable item of `draw` is, in a 330-wide window: the first point (in scan order)
//! at which ImGui reports it hovered.
std::map<ImGuiID, std::pair<float, float>> item_map(const std::function<void()>& draw) {
    test::create_headless_imgui(1280, 900);
    ImGuiIO& io = ImGui::GetIO();
    const auto frame = [&] {
        ImGui::NewFrame();
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(kSidePanelWidth, 880));
        ImGui::Begin("Panels", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
        ImGui::PushItemWidth(-side_panel_label_width());
        draw();
        ImGui::PopItemWidth();
        ImGui::End();
        ImGui::Render();
    };
    std::map<ImGuiID, std::pair<float, float>> where;
    for (float y = 4; y < 880; y += 4) {
        for (float x = 12; x < kSidePanelWidth; x += 20) {
            io.MousePos = ImVec2(x, y);
            frame();
            if (const ImGuiID id = GImGui->HoveredId; id != 0)
                where.emplace(id, std::pair{x, y});
        }
    }
    ImGui::DestroyContext();
    return where;
}

//! The items both maps hold are at the same places; returns how many they share.
int expect_same_places(const std::map<ImGuiID, std::pair<float, float>>& a,
                       const std::map<ImGuiID, std::pair<float, float>>& b) {
    int shared = 0;
    for (const auto& [id, at] : a) {
        const auto other = b.find(id);
        if (other == b.end())
            continue;
        ++shared;
        EXPECT_EQ(at, other->second) << "item " << id << " moved";
    }
    return shared;
}

TEST(StableLayout, groups_rows_keep_their_place_whether_or_not_the_selection_conflicts) {
    // The same groups; one selection is free, the other holds a grouped vertex (the line
    // "vertex N is anchored or grouped").
    Editor free_sel(icosphere(3)), conflict(icosphere(3));
    for (Editor* e : {&free_sel, &conflict}) {
        std::vector<int> a;
        for (int v = 100; v < 160; ++v)
            a.push_back(v);
        e->execute({{"type", "add_group"}, {"vertices", a}, {"kind", "handle"}});
        e->execute({{"type", "add_group"}, {"vertices", {300, 301}}, {"kind", "fixed"}});
    }
    free_sel.execute({{"type", "select"}, {"vertices", {400, 401}}});
    conflict.execute({{"type", "select"}, {"vertices", {100, 401}}});
    free_sel.finish();
    conflict.finish();
    ASSERT_LT(selection_conflict(free_sel.document()), 0);
    ASSERT_GE(selection_conflict(conflict.document()), 0);
    std::map<ImGuiID, std::pair<float, float>> maps[2];
    int k = 0;
    for (const Editor* e : {&free_sel, &conflict}) {
        UiState ui;
        ui.active_group = 0;
        const EditorView view = view_of(*e);
        UiActions out;
        maps[k++] = item_map([&] { groups_panel(view, ui, out); });
    }
    EXPECT_GE(expect_same_places(maps[0], maps[1]), 12) << "the panels share most items";
}

TEST(StableLayout, the_colormap_stays_put_when_the_eigen_solve_finishes) {
    Editor waiting(icosphere(3)), done(icosphere(3));
    // One still computing (its result not yet taken), one finished with its spectrum.
    done.execute(show_field_command({.kind = FieldKind::Eigenvector, .eigen_index = 2}));
    done.finish();
    ASSERT_TRUE(done.document().eigenvalues);
    waiting.execute(show_field_command({.kind = FieldKind::Eigenvector, .eigen_index = 2}));
    ASSERT_FALSE(waiting.document().eigenvalues);
    std::map<ImGuiID, std::pair<float, float>> maps[2];
    int k = 0;
    ImGuiID colormap = 0;
    for (const Editor* e : {&waiting, &done}) {
        UiState ui;
        const EditorView view = view_of(*e);
        UiActions out;
        maps[k++] = item_map([&] {
            fields_panel(view, ui, out);
            colormap = ImGui::GetID("Colormap");
        });
    }
    waiting.finish();
    ASSERT_TRUE(maps[0].count(colormap) && maps[1].count(colormap)) << "no colormap combo found";
    EXPECT_EQ(maps[0].at(colormap), maps[1].at(colormap)) << "the colormap combo moved";
    EXPECT_GE(expect_same_places(maps[0], maps[1]), 3);
}

}  // namespace
}  // namespace lapedit::ui
