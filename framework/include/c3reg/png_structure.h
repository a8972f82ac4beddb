// A PNG's chunk structure, checked before libpng sees the bytes: libpng reports a truncated or corrupt file by
// printing its own line on stderr ("libpng error: Read Error") before OpenCV answers with an empty image, so the
// first thing a user would read is not ours and names no file. A cut-short copy or a flipped bit is caught here
// instead, by the chunk lengths and every chunk's CRC-32, with the file, the byte offset and the chunk.
// Not checked: a zlib stream that does not inflate inside chunks whose CRCs hold (made so, not damaged on the way);
// libpng still prints "IDAT: incorrect header check" for it. Inflating the data here measured 73-82 % of the time of
// a whole decode of the test frames, where this walk costs 2 %.
#pragma once

#include <cstddef>
#include <string>

namespace c3reg {

// The first 4 bytes of PNG's 8-byte signature: enough to tell that a file means to be a PNG (the rest of the
// signature exists to catch text-mode transfers, which check_png_structure reports).
bool starts_like_png(const unsigned char* data, std::size_t size);

// Walks the chunks of a PNG file held in memory: the 8-byte signature, IHDR first with valid fields, every chunk's
// length within the file and its CRC-32, chunk types of letters, only the four critical chunks PNG defines, PLTE
// before IDAT (and present for palette images), the IDAT chunks consecutive, IEND present. Bytes after IEND are
// allowed (libpng ignores them). Error "NAME: byte N: ..." naming the chunk and what is wrong otherwise. Returns
// the offset just past IEND. It reads each byte once: the cost is one CRC-32 pass over the file.
std::size_t check_png_structure(const std::string& name, const unsigned char* data, std::size_t size);

}  // namespace c3reg
