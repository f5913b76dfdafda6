#pragma once
// SHA-256 of bytes, as 64 lowercase hex digits (what sha256sum prints), from OpenSSL's libcrypto.
#include <string>

namespace sm7::app {

std::string sha256_hex(const std::string& bytes);

}  // namespace sm7::app
