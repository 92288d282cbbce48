#pragma once
// Application-wide look: the default theme or a high-contrast one (palette and style sheet from
// resources/ui/*.qss, built into the binary).
class QApplication;

namespace rovis::ui {
void applyTheme(QApplication& app, bool high_contrast);
}  // namespace rovis::ui
