#include "ui/theme.h"

#include <QApplication>
#include <QFile>
#include <QFont>
#include <QPalette>
#include <QStyle>
#include <QStyleFactory>

namespace rovis::ui {

void applyTheme(QApplication& app, bool high_contrast) {
  QStyle* style = QStyleFactory::create("Fusion");
  app.setStyle(style);  // the application owns it
  QPalette p = style->standardPalette();
  if (high_contrast) {
    p.setColor(QPalette::Window, Qt::black);
    p.setColor(QPalette::WindowText, Qt::white);
    p.setColor(QPalette::Base, Qt::black);
    p.setColor(QPalette::AlternateBase, QColor(40, 40, 40));
    p.setColor(QPalette::Text, Qt::white);
    p.setColor(QPalette::Button, Qt::black);
    p.setColor(QPalette::ButtonText, Qt::white);
    p.setColor(QPalette::Highlight, Qt::yellow);
    p.setColor(QPalette::HighlightedText, Qt::black);
    p.setColor(QPalette::ToolTipBase, Qt::black);
    p.setColor(QPalette::ToolTipText, Qt::yellow);
  }
  app.setPalette(p);
  QFile qss(high_contrast ? ":/rovis/ui/high_contrast.qss" : ":/rovis/ui/normal.qss");
  app.setStyleSheet(qss.open(QIODevice::ReadOnly) ? QString::fromUtf8(qss.readAll()) : QString());
  QFont f = app.font();
  f.setPointSize(high_contrast ? 15 : 11);
  app.setFont(f);
}

}  // namespace rovis::ui
