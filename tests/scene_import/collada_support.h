// A crafted Collada file for the tests: a three-joint chain in centimetres and Z-up with an
// animated translation and rotation (collada_reader_test.cc states its joint positions).
#pragma once

#include <string>

namespace mocapdb::testing {

// Hips 100 cm up (z), Spine 50 cm above it, Head 30 cm above that. Over 0.3 s the hips move
// 100 cm along x and the spine turns 90 degrees about x, 30 degrees each 0.1 s.
std::string ColladaChain();

}  // namespace mocapdb::testing
