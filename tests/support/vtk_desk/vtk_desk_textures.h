#pragma once
// Textures of the VTK desk renderer: albedo images (CV_8UC3, BGR, linear reflectance * 255),
// drawn here from scratch and deliberately unlike core/sim's (other cover layouts, typefaces,
// wood, page edges with the boards' edges). Row 0 is the texture's top; the renderer maps it.
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace rovis::testing::vtk_tex {

struct CoverLook {
  cv::Scalar base, accent, ink;  // linear albedo in [0, 1], BGR
  int style = 0;                 // 0 band, 1 picture, 2 frame, 3 light cover with a picture
  bool glossy = false;
};

CoverLook coverLook(uint64_t seed);
// A cover of rows x cols texels: rows along the book's length, cols along its width.
cv::Mat cover(const CoverLook& look, const std::string& title, cv::Size size, uint64_t seed);
// The page edges of a side face, cols along the side, rows across the book's height (row 0 at
// the top); the boards' edges in the cover's colour at top and bottom.
cv::Mat pages(const CoverLook& look, cv::Size size, double board_fraction, uint64_t seed);
cv::Mat spine(const CoverLook& look, const std::string& title, cv::Size size);
cv::Mat deskTop(cv::Size size, uint64_t seed);  // rows along the desk's depth (X)
cv::Mat sheet(cv::Size size, uint64_t seed);
cv::Mat floorTexture(cv::Size size, uint64_t seed);
// The ArUco marker (DICT_4X4_50) on its white paper, the paper 1.25 times the marker's side.
cv::Mat marker(int id, int side_px);

}  // namespace rovis::testing::vtk_tex
