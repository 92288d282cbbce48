#pragma once
// The paper's closed loop as an evaluation method: the extremum-seeking controller
// (control/extremum_seeking.h) chooses T_H and T_HG on the left image's ROI, then the chain runs
// with them (T_L = low_ratio T_H of `base`).
#include "eval/evaluation.h"
#include "control/extremum_seeking.h"

namespace rovis::eval {

Method closedLoopMethod(const pipeline::ChainOptions& base = {},
                        const control::QualityOptions& quality = {},
                        const control::ControllerOptions& controller = {});

}  // namespace rovis::eval
