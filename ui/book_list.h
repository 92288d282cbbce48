#pragma once
// The recognised books as a table: id, position in mm, Psi in degrees, confidence. Selecting a
// row selects the book everywhere; the selection made elsewhere is shown here.
#include <vector>

#include <QTableWidget>

#include "ui/book_tracker.h"

namespace rovis::ui {

class BookList : public QTableWidget {
  Q_OBJECT
 public:
  explicit BookList(QWidget* parent = nullptr);
  void setBooks(const std::vector<TrackedBook>& books);
  void setSelected(int id);
  int idAt(int row) const;
  int rowOf(int id) const;

 signals:
  void bookSelected(int id);

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  bool updating_ = false;
  int selected_ = -1;
};

}  // namespace rovis::ui
