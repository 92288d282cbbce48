#pragma once
// What an image file is coded as, from its content.
#include <fstream>
#include <string>

namespace rovis {

// Whether the file is JPEG-coded (its first bytes FF D8 FF), whatever its name says; false for a
// file that cannot be read.
inline bool isJpegFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[3] = {0, 0, 0};
  in.read(reinterpret_cast<char*>(b), 3);
  return in.gcount() == 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

}  // namespace rovis
