#pragma once
// Classification of book candidates (paper Section III.C): a minimum-distance classifier on three
// features, the relative area A_r, the width-to-height ratio R_wh and the relative number of
// object pixels R_px, against a positive (book) and a negative (spurious) class mean.
#include <string>
#include <vector>

#include "features/book_candidates.h"

namespace rovis::classify {

struct BookFeatures {
  double area_ratio = 0;   // A_r = A_obj / A_f: candidate area over ROI area
  double aspect = 0;       // R_wh: shorter over longer mean side length, in (0, 1]
  double pixel_ratio = 0;  // R_px = N_f / N_b along the candidate's sides (N_b >= 1)
};

BookFeatures computeFeatures(const features::Candidate& c, double roi_area_px);

struct ClassifierOptions {
  // Class means (a, b, c) = (A_r, R_wh, R_px); defaults are the paper's Eq. (6).
  double a1 = 0.03, b1 = 0.9, c1 = 1.1;  // positives (books)
  double a2 = 0.01, b2 = 0.7, c2 = 2.5;  // negatives
  void check() const;  // throws rovis::Error(kBadArgument) on non-finite or identical means
};

struct Decision {
  bool is_book = false;
  double d_pos = 0, d_neg = 0;  // Eq. (4), (5)
  // (d_neg - d_pos) / (d_neg + d_pos): > 0 for books, 1 at the positive mean.
  double confidence = 0;
};

// Minimum distance: a book when D_pos < D_neg (see docs/paper-notes.md for the paper's "D_pos >
// D_neg", which contradicts its own classifier name).
Decision classify(const BookFeatures& f, const ClassifierOptions& o);

// Class means from labelled samples; throws rovis::Error(kBadArgument) if a class is empty.
ClassifierOptions train(const std::vector<BookFeatures>& positives,
                        const std::vector<BookFeatures>& negatives);

// OpenCV FileStorage with keys a1 b1 c1 a2 b2 c2 (and sample counts, informative).
ClassifierOptions loadClassifier(const std::string& path);  // throws rovis::Error
void saveClassifier(const ClassifierOptions& o, const std::string& path, int n_pos = 0,
                    int n_neg = 0);

}  // namespace rovis::classify
