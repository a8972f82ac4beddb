// The PNG structure check read_image runs before libpng: every PNG libpng writes is accepted to its last byte, every
// cut and every flipped bit of one is refused naming the byte, and each rule of the chunk order has its message.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include <zlib.h>

#include <cstdint>

#include "c3reg/image_io.h"
#include "c3reg/png_structure.h"
#include "test_helpers.h"

using Catch::Matchers::Contains;

namespace {

using Bytes = std::vector<unsigned char>;

Bytes encoded(const cv::Mat& image, const std::vector<int>& options = {}) {
  Bytes bytes;
  REQUIRE(cv::imencode(".png", image, bytes, options));
  return bytes;
}

std::string refusal(const Bytes& bytes) {
  return c3reg_test::error_of([&] { c3reg::check_png_structure("f.png", bytes.data(), bytes.size()); });
}

void put_u32(Bytes* out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<unsigned char>(v >> shift));
}

// A chunk with a correct CRC, so that only the rule under test is broken.
Bytes chunk(const std::string& type, const Bytes& data) {
  Bytes out;
  put_u32(&out, static_cast<std::uint32_t>(data.size()));
  Bytes typed(type.begin(), type.end());
  typed.insert(typed.end(), data.begin(), data.end());
  out.insert(out.end(), typed.begin(), typed.end());
  put_u32(&out, static_cast<std::uint32_t>(crc32(0, typed.data(), static_cast<uInt>(typed.size()))));
  return out;
}

Bytes ihdr(std::uint32_t w, std::uint32_t h, unsigned char depth, unsigned char colour_type) {
  Bytes d;
  put_u32(&d, w);
  put_u32(&d, h);
  for (unsigned char b : {depth, colour_type, static_cast<unsigned char>(0), static_cast<unsigned char>(0),
                          static_cast<unsigned char>(0)})
    d.push_back(b);
  return chunk("IHDR", d);
}

Bytes file_of(const std::vector<Bytes>& chunks) {
  Bytes out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (const Bytes& c : chunks) out.insert(out.end(), c.begin(), c.end());
  return out;
}

}  // namespace

TEST_CASE("png: every PNG libpng writes is accepted to its last byte, every cut and flipped bit is refused",
          "[png][bad_input]") {
  cv::Mat grey(5, 7, CV_8UC1), depth(4, 6, CV_16UC1), colour(3, 4, CV_8UC3), rgba(3, 3, CV_8UC4);
  cv::randu(grey, 0, 256);
  cv::randu(depth, 0, 65536);
  cv::randu(colour, 0, 256);
  cv::randu(rgba, 0, 256);
  for (const cv::Mat& image : {grey, depth, colour, rgba}) {
    const Bytes png = encoded(image);
    INFO(image.channels() << " channels, depth " << image.depth() << ", " << png.size() << " bytes");
    REQUIRE(c3reg::starts_like_png(png.data(), png.size()));
    CHECK(c3reg::check_png_structure("f.png", png.data(), png.size()) == png.size());
    for (std::size_t cut = 0; cut < png.size(); ++cut) {
      const Bytes prefix(png.begin(), png.begin() + static_cast<std::ptrdiff_t>(cut));
      const std::string e = refusal(prefix);
      INFO("cut to " << cut);
      CHECK_THAT(e, Contains("f.png: byte ") && (Contains("truncated") || Contains("ends inside the 8-byte")));
    }
    for (std::size_t at = 0; at < png.size(); ++at)
      for (int bit = 0; bit < 8; ++bit) {
        Bytes flipped = png;
        flipped[at] ^= static_cast<unsigned char>(1 << bit);
        INFO("bit " << bit << " of byte " << at);
        CHECK_THAT(refusal(flipped), Contains("f.png: byte "));
      }
  }
  // Bytes after IEND are ignored, as libpng ignores them; the end returned is IEND's.
  Bytes padded = encoded(grey);
  const std::size_t end = padded.size();
  padded.insert(padded.end(), {'x', 'y', 'z'});
  CHECK(c3reg::check_png_structure("f.png", padded.data(), padded.size()) == end);
}

TEST_CASE("png: a chunk out of order, a bad IHDR or an unknown critical chunk is refused at its byte",
          "[png][bad_input]") {
  // 1x1 8-bit grey: a filter byte and one pixel, zlib-compressed.
  const Bytes idat = chunk("IDAT", {0x78, 0x9c, 0x63, 0x60, 0x00, 0x00, 0x00, 0x02, 0x00, 0x01});
  const Bytes iend = chunk("IEND", {});
  const Bytes header = ihdr(1, 1, 8, 0);
  CHECK(refusal(file_of({header, idat, iend})).empty());
  CHECK(refusal(file_of({header, chunk("tEXt", {'a', 0, 'b'}), idat, idat, iend})).empty());
  CHECK_THAT(refusal(file_of({idat, iend})),
             Contains("byte 8:") && Contains("the first chunk is 'IDAT', expected IHDR"));
  CHECK_THAT(refusal(file_of({header, idat})), Contains("byte 55:") && Contains("without an IEND chunk (truncated)"));
  CHECK_THAT(refusal(file_of({header, iend})), Contains("byte 33:") && Contains("before any IDAT"));
  CHECK_THAT(refusal(file_of({header, header, idat, iend})), Contains("byte 33:") && Contains("a second IHDR"));
  CHECK_THAT(refusal(file_of({header, idat, chunk("tEXt", {'a', 0, 'b'}), idat, iend})),
             Contains("byte 70:") && Contains("must be consecutive"));
  CHECK_THAT(refusal(file_of({header, chunk("QQQQ", {}), idat, iend})),
             Contains("byte 33:") && Contains("'QQQQ' is critical but not one PNG defines"));
  CHECK_THAT(refusal(file_of({header, chunk("a1cd", {}), idat, iend})), Contains("not four letters"));
  CHECK_THAT(refusal(file_of({ihdr(1, 1, 16, 3), idat, iend})), Contains("colour type 3 with bit depth 16"));
  CHECK_THAT(refusal(file_of({ihdr(0, 1, 8, 0), idat, iend})), Contains("a size of 0x1"));
  CHECK_THAT(refusal(file_of({ihdr(1, 1, 8, 3), idat, iend})), Contains("IDAT before a PLTE chunk"));
  CHECK(refusal(file_of({ihdr(1, 1, 8, 3), chunk("PLTE", {1, 2, 3}), idat, iend})).empty());
  CHECK_THAT(refusal(file_of({ihdr(1, 1, 8, 3), chunk("PLTE", {1, 2}), idat, iend})), Contains("PLTE holds 2 bytes"));
  Bytes text_mode = file_of({header, idat, iend});
  text_mode.erase(text_mode.begin() + 4);  // "\r\n" became "\n"
  CHECK_THAT(refusal(text_mode), Contains("byte 0:") && Contains("signature is damaged"));
}

TEST_CASE("png: read_image refuses a truncated file by name and still reads a sound one as OpenCV does",
          "[png][bad_input]") {
  c3reg_test::TempDir dir("png");
  cv::Mat depth(9, 11, CV_16UC1);
  cv::randu(depth, 0, 65536);
  c3reg::write_image(dir / "d.png", depth);
  const cv::Mat read = c3reg::read_image(dir / "d.png");
  REQUIRE(read.type() == CV_16UC1);
  CHECK(cv::countNonZero(read != depth) == 0);
  const Bytes png = encoded(depth);
  c3reg_test::write_file(dir / "cut.png", std::string(png.begin(), png.end() - 13));  // IEND gone, one byte more
  CHECK_THAT(c3reg_test::error_of([&] { c3reg::read_image(dir / "cut.png"); }),
             Contains(dir / "cut.png: byte ") && Contains("truncated"));
}
