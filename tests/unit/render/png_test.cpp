// PNG encoding (render/png.hpp): the bytes decode back to the same pixels.
#include <gtest/gtest.h>
#include <png.h>

#include <cstring>

#include "eyesim/render/png.hpp"

namespace eyesim::render {
namespace {

Image decode(const std::string& bytes) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()));
  img.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgb.resize(PNG_IMAGE_SIZE(img));
  EXPECT_TRUE(png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr));
  return out;
}

TEST(Png, EncodedImageDecodesToTheSamePixelsTopRowFirst) {
  Image im;
  im.width = 7;
  im.height = 5;
  im.rgb.resize(7 * 5 * 3);
  for (size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = static_cast<std::uint8_t>((i * 37) % 256);
  const std::string png = encode_png(im);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const Image back = decode(png);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.rgb, im.rgb);
}

TEST(Png, InconsistentImageIsRefused) {
  Image im;
  im.width = 4;
  im.height = 4;
  im.rgb.resize(10);
  EXPECT_THROW(encode_png(im), std::invalid_argument);
}

TEST(Png, WriteIsAtomicAndReadable) {
  Image im;
  im.width = 2;
  im.height = 1;
  im.rgb = {255, 0, 0, 0, 0, 255};
  const std::string path = ::testing::TempDir() + "eyesim_render_png_test.png";
  write_png_file(path, im);
  FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_TRUE(f);
  std::string bytes;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.append(buf, n);
  std::fclose(f);
  EXPECT_EQ(decode(bytes).rgb, im.rgb);
  EXPECT_THROW(write_png_file("/nonexistent/dir/x.png", im), std::exception);
}

}  // namespace
}  // namespace eyesim::render
