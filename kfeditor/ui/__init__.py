"""kfeditor.ui: the imgui-bundle editor (hello_imgui docking host, the
Keyframes and Speed Curve windows).  Entry point: ``app.run_editor``."""
