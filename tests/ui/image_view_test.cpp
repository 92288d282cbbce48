// The image view's overlays drawn from a chain result built by hand.
#include <gtest/gtest.h>

#include <memory>

#include <QImage>

#include "ui/image_view.h"

namespace rovis::ui {
namespace {

TEST(ImageView, OutlinesDroppedAsCoverPartsAreShownWithTheCandidates) {
  ImageView view(ImageView::Side::kLeft);
  view.resize(640, 480);
  OverlayToggles layers;
  layers.candidates = true;
  view.setLayers(layers);
  ProcessedFrame f;
  f.frame.sequence = 1;
  f.frame.left = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 120, 150));
  f.frame.right = f.frame.left.clone();
  auto result = std::make_shared<pipeline::StereoResult>();
  result->left.roi.rect = cv::Rect(0, 0, 640, 480);
  result->right.roi.rect = result->left.roi.rect;
  f.result = result;
  view.setFrame(f);
  const QImage plain = view.grab().toImage();
  auto dropped = std::make_shared<pipeline::StereoResult>(*result);
  dropped->dropped_parts_left.push_back(
      Quad{cv::Point2d(200, 150), cv::Point2d(400, 160), cv::Point2d(390, 300), cv::Point2d(210, 290)});
  f.result = dropped;
  view.setFrame(f);
  const QImage with_part = view.grab().toImage();
  EXPECT_NE(plain, with_part);
  // Only with the candidates layer on.
  layers.candidates = false;
  view.setLayers(layers);
  EXPECT_EQ(view.grab().toImage(), plain);
}

}  // namespace
}  // namespace rovis::ui
