#include "ui/language.h"

#include <QCoreApplication>
#include <QTranslator>

namespace rovis::ui {

Language::Language() = default;
Language::~Language() {
  if (translator_) QCoreApplication::removeTranslator(translator_.get());
}

QStringList Language::available() { return {"en", "de"}; }

bool Language::set(const QString& code) {
  if (code == current_) return true;
  if (code == "en") {
    if (translator_) QCoreApplication::removeTranslator(translator_.get());
    translator_.reset();
    current_ = code;
    return true;
  }
  auto t = std::make_unique<QTranslator>();
  if (!t->load(":/i18n/rovis_" + code + ".qm")) return false;
  if (translator_) QCoreApplication::removeTranslator(translator_.get());
  translator_ = std::move(t);
  QCoreApplication::installTranslator(translator_.get());
  current_ = code;
  return true;
}

}  // namespace rovis::ui
