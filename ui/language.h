#pragma once
// The interface language: English source strings, translations built into the binary
// (translations/rovis_de.ts -> :/i18n/rovis_de.qm). Switching sends every widget a
// LanguageChange event; widgets retranslate themselves.
#include <memory>

#include <QString>
#include <QStringList>

class QTranslator;

namespace rovis::ui {

class Language {
 public:
  Language();
  ~Language();
  static QStringList available();  // "en", "de"
  bool set(const QString& code);   // false when there is no such translation
  QString current() const { return current_; }

 private:
  std::unique_ptr<QTranslator> translator_;
  QString current_ = "en";
};

}  // namespace rovis::ui
