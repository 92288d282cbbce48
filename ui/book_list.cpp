#include "ui/book_list.h"

#include <QEvent>
#include <QHeaderView>
#include <QSignalBlocker>

namespace rovis::ui {

BookList::BookList(QWidget* parent) : QTableWidget(0, 6, parent) {
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setSelectionMode(QAbstractItemView::SingleSelection);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  setFocusPolicy(Qt::NoFocus);  // the window's keys (N, P, Enter, Esc) drive the selection
  verticalHeader()->setVisible(false);
  verticalHeader()->setDefaultSectionSize(34);  // large rows to click
  horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  horizontalHeader()->setStretchLastSection(true);
  connect(this, &QTableWidget::itemSelectionChanged, this, [this] {
    if (updating_) return;
    const auto rows = selectionModel()->selectedRows();
    const int id = rows.isEmpty() ? -1 : idAt(rows.first().row());
    selected_ = id;
    emit bookSelected(id);
  });
  retranslate();
}

int BookList::idAt(int row) const {
  const QTableWidgetItem* it = item(row, 0);
  return it ? it->data(Qt::UserRole).toInt() : -1;
}

int BookList::rowOf(int id) const {
  for (int r = 0; r < rowCount(); ++r)
    if (idAt(r) == id) return r;
  return -1;
}

void BookList::setBooks(const std::vector<TrackedBook>& books) {
  updating_ = true;
  setRowCount(static_cast<int>(books.size()));
  for (int r = 0; r < rowCount(); ++r) {
    const TrackedBook& b = books[r];
    const auto& o = b.book.frame.origin;
    const QString cells[6] = {QString::number(b.id),
                              QString::number(o[0] * 1000, 'f', 0),
                              QString::number(o[1] * 1000, 'f', 0),
                              QString::number(o[2] * 1000, 'f', 0),
                              QString::number(b.book.frame.psi_deg, 'f', 1),
                              QString::number(b.book.confidence, 'f', 2)};
    for (int c = 0; c < 6; ++c) {
      QTableWidgetItem* it = item(r, c);
      if (!it) setItem(r, c, it = new QTableWidgetItem);
      it->setText(cells[c]);
      it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      if (c == 0) it->setData(Qt::UserRole, b.id);
    }
  }
  const int row = rowOf(selected_);
  if (row >= 0) selectRow(row);
  else clearSelection();
  updating_ = false;
}

void BookList::setSelected(int id) {
  selected_ = id;
  updating_ = true;
  const int row = rowOf(id);
  if (row >= 0) {
    selectRow(row);
    scrollToItem(item(row, 0));
  } else {
    clearSelection();
  }
  updating_ = false;
}

void BookList::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QTableWidget::changeEvent(e);
}

void BookList::retranslate() {
  setHorizontalHeaderLabels({tr("Book"), tr("X [mm]"), tr("Y [mm]"), tr("Z [mm]"), tr("Psi [deg]"),
                             tr("Confidence")});
}

}  // namespace rovis::ui
