// libFuzzer harness of the PNG structure check (png_structure.cpp) that read_image runs on every frame, mask and
// depth file before libpng sees it: it must refuse with a c3reg::Error, never read past the bytes it was given
// (ASan), and what it accepts must end within the input and be refused once cut anywhere short of that end.
#include "c3reg/png_structure.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  // A copy of exactly `size` bytes on the heap, so ASan sees a read one past the end.
  const std::vector<unsigned char> bytes(data, data + size);
  c3reg_fuzz::expect_clean([&] {
    const std::size_t end = c3reg::check_png_structure("fuzz.png", bytes.data(), bytes.size());
    // Signature, IHDR, one IDAT and IEND at the least.
    c3reg_fuzz::check(end >= 8 + 25 + 12 + 12 && end <= bytes.size(), "check_png_structure's end is out of range");
    for (std::size_t cut : {end - 1, end - 4, end / 2, std::size_t{8 + 25}}) {
      const std::vector<unsigned char> prefix(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut));
      bool refused = false;
      try {
        c3reg::check_png_structure("fuzz.png", prefix.data(), prefix.size());
      } catch (const c3reg::Error&) {
        refused = true;
      }
      c3reg_fuzz::check(
          refused, "a PNG cut to " + std::to_string(cut) + " of its " + std::to_string(end) + " bytes was accepted");
    }
  });
  return 0;
}
