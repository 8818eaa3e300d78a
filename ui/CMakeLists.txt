# ui/: Dear ImGui panels and interaction tools. They read EditorState and emit Commands; they
# never call a solver or GL directly. Arrives with the editor (issue: the editor).
