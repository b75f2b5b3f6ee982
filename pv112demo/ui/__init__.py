"""The window: ImGui renderer and input, panels, the command manipulation window."""
