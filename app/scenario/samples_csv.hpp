#pragma once
// Vision samples from a CSV file, for `sm7sim fit-camera`.
//
// The first line is a header naming the columns, in any order: Fx_mm, Fy_mm, Fz_mm (the tool
// point), detected_x_px, detected_y_px (where a camera saw it, image.hpp's pixel convention; their
// old names Xc_px, Yc_px are read as these) and optionally weight (the sample's entry of W, >= 0; 1
// when absent). Every further line is one sample with one number per column. Fields are trimmed of spaces and tabs; CRLF line ends, a UTF-8 byte-order mark and
// blank lines at the end are accepted. Anything else wrong throws UserError "FILE:LINE: what,
// expected what" (a file that cannot be opened: "FILE: ...").
#include <istream>
#include <string>
#include <vector>

#include "vision/parameter_estimator.hpp"

namespace sm7::app {

std::vector<vision::Sample> read_samples_csv(const std::string& path);

// The same from a stream; path only names the source in messages.
std::vector<vision::Sample> parse_samples_csv(std::istream& in, const std::string& path);

}  // namespace sm7::app
