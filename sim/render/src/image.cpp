#include "rearrange/render/image.h"

#include <gif_lib.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "rearrange/common/file_io.h"
#include "rearrange/common/input_error.h"

namespace rearrange::render {

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3) {
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

namespace {

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

struct PngReadSource {
  const std::string* bytes;
  std::size_t offset;
};

void readBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* src = static_cast<PngReadSource*>(png_get_io_ptr(png));
  if (src->offset + length > src->bytes->size()) png_error(png, "truncated");
  std::memcpy(data, src->bytes->data() + src->offset, length);
  src->offset += length;
}

}  // namespace

std::vector<std::uint8_t> encodePng(const Image& image) {
  std::vector<std::uint8_t> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("PNG encoding failed");
  }
  png_set_write_fn(png, &out, appendBytes, nullptr);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, const_cast<png_bytep>(&image.rgb[static_cast<std::size_t>(y) * image.width * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

void writePng(const std::string& path, const Image& image) {
  const std::vector<std::uint8_t> bytes = encodePng(image);
  writeOutputFile(path, std::string(bytes.begin(), bytes.end()));
}

Image readPng(const std::string& path) {
  const std::string bytes = readFile(path);
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8))
    throw InputError(path + ": not a PNG file");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  Image img;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path + ": corrupt PNG file");
  }
  PngReadSource src{&bytes, 0};
  png_set_read_fn(png, &src, readBytes);
  png_read_info(png, info);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_palette_to_rgb(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  img = Image(static_cast<int>(png_get_image_width(png, info)), static_cast<int>(png_get_image_height(png, info)));
  if (png_get_rowbytes(png, info) != static_cast<std::size_t>(img.width) * 3) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path + ": unsupported PNG layout");
  }
  for (int y = 0; y < img.height; ++y) png_read_row(png, &img.rgb[static_cast<std::size_t>(y) * img.width * 3], nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

// --- GIF and MP4 files --------------------------------------------------------------------

bool ffmpegAvailable() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

// Record by record, one line in memory: long animations decode in constant memory.
GifInfo readGifInfo(const std::string& path) {
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  if (!gif) throw InputError(path + ": not a GIF file (" + GifErrorString(error) + ")");
  GifInfo info;
  info.width = gif->SWidth;
  info.height = gif->SHeight;
  std::vector<GifPixelType> line;
  bool ok = true;
  for (GifRecordType type = UNDEFINED_RECORD_TYPE; ok && type != TERMINATE_RECORD_TYPE;) {
    ok = DGifGetRecordType(gif, &type) == GIF_OK;
    if (ok && type == IMAGE_DESC_RECORD_TYPE) {
      ok = DGifGetImageDesc(gif) == GIF_OK && gif->Image.Width > 0;
      line.resize(ok ? static_cast<std::size_t>(gif->Image.Width) : 0);
      for (int y = 0; ok && y < gif->Image.Height; ++y) ok = DGifGetLine(gif, line.data(), gif->Image.Width) == GIF_OK;
      info.frames += ok;
    } else if (ok && type == EXTENSION_RECORD_TYPE) {
      int code = 0;
      GifByteType* block = nullptr;
      ok = DGifGetExtension(gif, &code, &block) == GIF_OK;
      while (ok && block) ok = DGifGetExtensionNext(gif, &block) == GIF_OK;
    }
  }
  DGifCloseFile(gif, &error);
  if (!ok) throw InputError(path + ": corrupt GIF file");
  return info;
}

}  // namespace rearrange::render
