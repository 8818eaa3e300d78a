#pragma once

//! \file SHA-256 (FIPS 180-4), used to tie a session to the exact mesh file it was made on.

#include <string>

namespace lapedit {

//! Lower-case hex digest of `data`.
std::string sha256_hex(const std::string& data);

//! Lower-case hex digest of a file's bytes.
//! \throw IOException naming the file if it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace lapedit
