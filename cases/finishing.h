// The finishing cases of thesis §5.5: Sphere, Bottle and Handset as base curves in XZ plus offset tables.
#pragma once

#include "case_files.h"

namespace vepro::cases {

// Points per base curve: the thesis' Bcur holds 1000 X and 1000 Z words (Table 5-3).
constexpr std::size_t kFinishingCurvePoints = 1000;

// Hemisphere R 50 mm: one base semicircle, 100 passes 1 mm apart, pass offset r = sqrt(R² - y²) - R.
CaseData make_sphere();
// Bottle lying along Y, 100 mm long, main radius 20 mm: one base semicircle, 100 passes, r = profile(y) - 20 mm.
CaseData make_bottle();
// Handset 86 x 240 x 36 mm: 50 different base curves (sections of an analytic surface), offset table of zeros.
CaseData make_handset();

}  // namespace vepro::cases
