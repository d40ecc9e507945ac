// What `grainstorm run` prints for people (scripts use --json).
#pragma once

#include <ostream>
#include <string>

#include "grainstorm/frame.hpp"

namespace grainstorm::client {

std::string frame_line(const Frame& frame);
void print_summary(std::ostream& out, const Summary& summary);
// One row per bin from the first to the last non-empty one, bars scaled to the fullest bin.
void print_histogram(std::ostream& out, const Histogram& histogram);

}  // namespace grainstorm::client
