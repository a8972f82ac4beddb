// A PNG's chunk structure (the PNG specification, 3rd ed., sections 5 and 11.2), checked with zlib's CRC-32.
#include "c3reg/png_structure.h"

#include <zlib.h>

#include <cstdint>
#include <cstring>

#include "c3reg/error.h"

namespace c3reg {

namespace {

const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::uint32_t kMaxChunkLength = 0x7fffffffu;  // the specification's limit
constexpr std::uint32_t kMaxSide = 1000000;             // libpng's default user limit on width and height

std::uint32_t big_endian(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

bool is_letter(unsigned char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

std::string hex(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", v);
  return text;
}

// A chunk type for a message: its four letters, or their byte values when they are not letters.
std::string type_text(const unsigned char* p) {
  std::string letters(reinterpret_cast<const char*>(p), 4), bytes;
  bool printable = true;
  for (int i = 0; i < 4; ++i) {
    printable = printable && is_letter(p[i]);
    bytes += (i ? " " : "") + std::to_string(p[i]);
  }
  return printable ? "'" + letters + "'" : "of bytes " + bytes;
}

// The colour type's allowed bit depths (table 11.1).
bool valid_depth(unsigned colour_type, unsigned bit_depth) {
  switch (colour_type) {
    case 0: return bit_depth == 1 || bit_depth == 2 || bit_depth == 4 || bit_depth == 8 || bit_depth == 16;
    case 3: return bit_depth == 1 || bit_depth == 2 || bit_depth == 4 || bit_depth == 8;
    case 2:
    case 4:
    case 6: return bit_depth == 8 || bit_depth == 16;
    default: return false;
  }
}

[[noreturn]] void refuse(const std::string& name, std::size_t offset, const std::string& what) {
  fail(name + ": byte " + std::to_string(offset) + ": not a valid PNG: " + what);
}

}  // namespace

bool starts_like_png(const unsigned char* data, std::size_t size) {
  return size >= 4 && std::memcmp(data, kSignature, 4) == 0;
}

std::size_t check_png_structure(const std::string& name, const unsigned char* data, std::size_t size) {
  if (size < 8)
    refuse(name, size, "the file ends inside the 8-byte signature (" + std::to_string(size) + " bytes in all)");
  if (std::memcmp(data, kSignature, 8) != 0)
    refuse(name, 0, "the 8-byte PNG signature is damaged (a transfer that changed line endings does this)");
  bool seen_plte = false, seen_idat = false, idat_ended = false;
  unsigned colour_type = 0;
  std::size_t at = 8;
  for (int index = 0;; ++index) {
    const std::string nth = "chunk " + std::to_string(index + 1);
    if (size - at < 8) {
      if (at == size)
        refuse(name, at, "the file ends after " + std::to_string(index) + " chunks without an IEND chunk (truncated)");
      refuse(name, at, "the file ends inside the header of " + nth + " (truncated)");
    }
    const std::uint32_t length = big_endian(data + at);
    const unsigned char* type = data + at + 4;
    const std::string chunk = nth + " " + type_text(type);
    if (length > kMaxChunkLength)
      refuse(name, at, chunk + " declares " + std::to_string(length) + " data bytes, more than PNG allows");
    if (!(is_letter(type[0]) && is_letter(type[1]) && is_letter(type[2]) && is_letter(type[3])))
      refuse(name, at + 4, nth + " has a type " + type_text(type) + ", not four letters");
    if (size - at - 8 < std::size_t{length} + 4)
      refuse(name, size,
             chunk + " starting at byte " + std::to_string(at) + " declares " + std::to_string(length) +
                 " data bytes, but the file ends " + std::to_string(size - at - 8) +
                 " bytes after its header (truncated)");
    const unsigned char* body = data + at + 8;
    const std::uint32_t stored = big_endian(body + length);
    // The CRC covers the type and the data, not the length (section 5.3).
    const std::uint32_t computed =
        static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), type, static_cast<uInt>(length + 4)));
    if (stored != computed)
      refuse(name, at,
             chunk + " of " + std::to_string(length) + " bytes has CRC-32 " + hex(stored) + ", its bytes give " +
                 hex(computed) + " (the file is corrupt)");
    const std::string t(reinterpret_cast<const char*>(type), 4);
    if (index == 0) {
      if (t != "IHDR") refuse(name, at, "the first chunk is " + type_text(type) + ", expected IHDR");
      if (length != 13) refuse(name, at, "IHDR holds " + std::to_string(length) + " bytes, expected 13");
      const std::uint32_t width = big_endian(body), height = big_endian(body + 4);
      const unsigned bit_depth = body[8], compression = body[10], filter = body[11], interlace = body[12];
      colour_type = body[9];
      if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide)
        refuse(name, at + 8,
               "IHDR gives a size of " + std::to_string(width) + "x" + std::to_string(height) +
                   ", expected each side 1 to " + std::to_string(kMaxSide) + " pixels");
      if (!valid_depth(colour_type, bit_depth))
        refuse(name, at + 16,
               "IHDR gives colour type " + std::to_string(colour_type) + " with bit depth " +
                   std::to_string(bit_depth) + ", which PNG does not define");
      if (compression != 0 || filter != 0 || interlace > 1)
        refuse(name, at + 18,
               "IHDR gives compression " + std::to_string(compression) + ", filter " + std::to_string(filter) +
                   ", interlace " + std::to_string(interlace) + "; PNG defines 0, 0 and 0 or 1");
    } else if (t == "IHDR") {
      refuse(name, at, "a second IHDR chunk (" + nth + ")");
    } else if (t == "PLTE") {
      if (seen_plte || seen_idat)
        refuse(name, at, "PLTE as " + nth + ", after " + (seen_plte ? "another PLTE" : "IDAT"));
      if (length == 0 || length % 3 != 0 || length > 3 * 256)
        refuse(name, at, "PLTE holds " + std::to_string(length) + " bytes, expected 3 per entry for 1 to 256 entries");
      seen_plte = true;
    } else if (t == "IDAT") {
      if (idat_ended)
        refuse(name, at, "IDAT as " + nth + " after other chunks followed the first IDATs; they must be consecutive");
      if (colour_type == 3 && !seen_plte) refuse(name, at, "IDAT before a PLTE chunk, which a palette image needs");
      seen_idat = true;
    } else if (t == "IEND") {
      if (!seen_idat) refuse(name, at, "IEND as " + nth + " before any IDAT chunk: no image data");
      return at + 12 + length;
    } else if (type[0] >= 'A' && type[0] <= 'Z') {
      // An upper-case first letter marks a chunk the decoder must understand (section 5.4); PNG defines four.
      refuse(name, at, chunk + " is critical but not one PNG defines");
    }
    if (seen_idat && t != "IDAT") idat_ended = true;
    at += 12 + std::size_t{length};
  }
}

}  // namespace c3reg
