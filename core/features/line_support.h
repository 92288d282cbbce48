#pragma once
// Edge evidence along Hough lines, for the candidate search (features/book_candidates.h): how
// much of a side between two points is backed by edge pixels, in O(1) per side, and the same
// over what occluders leave seen.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "segmentation/boundary_segmentation.h"

namespace rovis::features {

struct SideCount {
  int samples = 0;     // one per row (steep lines) or column of the side
  int backed = 0;      // samples with an edge pixel within the support tolerance
  int foreground = 0;  // N_f of this side
  int background = 0;  // N_b of this side
};

// Edge evidence along every line, precomputed once per segmentation (prefix sums over the
// line's rows or columns) so that any side's counts are an O(1) look-up.
class LineSupport {
 public:
  LineSupport(const segmentation::Segmentation& s, double tolerance_px, double alignment_tol_deg);
  // The same for other lines than the segmentation's (full-image coordinates).
  LineSupport(const segmentation::Segmentation& s, const std::vector<segmentation::Line>& lines,
              double tolerance_px, double alignment_tol_deg);
  // Profiles for more lines (indices continue), of the same segmentation.
  void add(const segmentation::Segmentation& s, const std::vector<segmentation::Line>& more);
  SideCount count(int line, const cv::Point2d& from, const cv::Point2d& to) const;
  // Whether it was built for this segmentation (the same edge image and lines) with these
  // tolerances.
  bool builtFor(const segmentation::Segmentation& s, double tolerance_px,
                double alignment_tol_deg) const;
  // Ends of the runs of backed samples along the line of at least min_run samples (gaps up to
  // max_gap), full-image pixels, except ends next to hidden samples (hide()): where a border
  // stops in the open, at a corner.
  std::vector<cv::Point2d> freeRunEnds(int line, int min_run, int max_gap) const;
  // Marks what is hidden: `labels` (CV_8U, the ROI's size), a bit per occluder.
  void hide(const cv::Mat& labels);
  // The bits of the labels the line passes over inside the ROI (0 before hide()).
  uint8_t crosses(int line) const { return crosses_.empty() ? 0 : crosses_[line]; }
  // The bits of the occluders where an edge run along the line stops or starts (0 before hide()):
  // what a border passing under an occluder shows.
  uint8_t touches(int line) const { return touches_.empty() ? 0 : touches_[line]; }
  // count() over the samples of the side where the labels have none of `bits` set;
  // *hidden_samples receives the others.
  SideCount countSeen(int line, const cv::Point2d& from, const cv::Point2d& to, uint8_t bits,
                      int* hidden_samples) const;

 private:
  struct Profile {
    bool steep = false;   // walks rows (else columns)
    double c = 1, s = 0;  // cos and sin of the line's theta
    int first = 0;        // first row or column
    std::vector<int> backed, fg, bg;  // prefix sums
    std::vector<int> hid, hid_backed, hid_fg, hid_bg;  // the same over hidden samples (hide())
  };
  // Sample index range [ka, kb) of the side and its number of samples.
  void range(int line, const cv::Point2d& from, const cv::Point2d& to, int* ka, int* kb,
             int* samples) const;
  // Where line i is at major coordinate `major` (a row of a steep line, else a column), in ROI
  // pixels; false outside the ROI.
  bool at(int i, int major, cv::Point* roi_px) const;
  // The hidden-sample prefix sums, crosses_ and touches_ of line i from labels_.
  void hideProfile(size_t i);

  std::vector<Profile> profiles_;
  std::vector<segmentation::Line> lines_;
  cv::Rect rect_;
  const uchar* edges_data_ = nullptr;  // the segmentation's edge image it was built on
  double tolerance_px_ = 0, alignment_tol_deg_ = 0;
  cv::Mat labels_;
  std::vector<uint8_t> crosses_, touches_;
};

}  // namespace rovis::features
