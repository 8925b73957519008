// Copies between std::string and the char[N+1] arrays idlc generates for IDL string<N>.
#pragma once

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dive::dds {

// Copies `src` into `dst` and NUL-terminates it. Throws std::length_error if it does not fit
// (N - 1 characters): use it for keys and ids, where a silently cut value is a different value.
template <std::size_t N>
void set_string(char (&dst)[N], std::string_view src) {
  static_assert(N >= 1);
  if (src.size() > N - 1) {
    throw std::length_error("string of " + std::to_string(src.size()) + " bytes does not fit a string<" +
                            std::to_string(N - 1) + "> field: '" + std::string(src) + "'");
  }
  std::memcpy(dst, src.data(), src.size());
  std::memset(dst + src.size(), 0, N - src.size());
}

// As set_string but cuts `src` to fit, never inside a UTF-8 sequence: for free text (details,
// reasons) where a shortened message beats an exception.
template <std::size_t N>
void set_string_truncated(char (&dst)[N], std::string_view src) {
  static_assert(N >= 1);
  if (src.size() > N - 1) {
    std::size_t len = N - 1;
    while (len > 0 && (static_cast<unsigned char>(src[len]) & 0xC0U) == 0x80U) {
      --len;  // src[len] continues a multi-byte character: cut before that character
    }
    src = src.substr(0, len);
  }
  set_string(dst, src);
}

// The string held in `src`, stopping at the first NUL or at N bytes if a peer sent none.
template <std::size_t N>
std::string get_string(const char (&src)[N]) {
  std::size_t len = 0;
  while (len < N && src[len] != '\0') {
    ++len;
  }
  return std::string(src, len);
}

}  // namespace dive::dds
