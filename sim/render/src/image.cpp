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

// --- GIF ---------------------------------------------------------------------------------

namespace {

int appendGif(GifFileType* gif, const GifByteType* data, int length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(gif->UserData);
  out->insert(out->end(), data, data + length);
  return length;
}

void check(int ok, GifFileType* gif, const char* what) {
  if (ok != GIF_OK) {
    const int err = gif ? gif->Error : 0;
    throw std::runtime_error(std::string("GIF encoding failed at ") + what + ": " + GifErrorString(err));
  }
}

}  // namespace

void GifAnimation::add(const Image& frame) {
  if (!frames_.empty() && (frame.width != frames_[0].width || frame.height != frames_[0].height))
    throw std::invalid_argument("GifAnimation: every frame must have the first frame's size");
  frames_.push_back(frame);
}

std::vector<std::uint8_t> GifAnimation::encode() const {
  if (frames_.empty()) throw std::logic_error("GifAnimation: no frames");
  std::vector<std::uint8_t> out;
  int error = 0;
  GifFileType* gif = EGifOpen(&out, appendGif, &error);
  if (!gif) throw std::runtime_error(std::string("EGifOpen: ") + GifErrorString(error));
  const int w = frames_[0].width, h = frames_[0].height;
  try {
    EGifSetGifVersion(gif, true);
    check(EGifPutScreenDesc(gif, w, h, 8, 0, nullptr), gif, "screen");
    // loop forever (NETSCAPE2.0 application extension)
    const unsigned char loop[3] = {1, 0, 0};
    check(EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE), gif, "loop");
    check(EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0"), gif, "loop");
    check(EGifPutExtensionBlock(gif, 3, loop), gif, "loop");
    check(EGifPutExtensionTrailer(gif), gif, "loop");
    const int delay_cs = std::max(1, static_cast<int>(std::lround(100.0 / fps_)));
    const std::size_t n = static_cast<std::size_t>(w) * h;
    std::vector<GifByteType> r(n), g(n), b(n), indices(n);
    for (const Image& f : frames_) {
      for (std::size_t i = 0; i < n; ++i) {
        r[i] = f.rgb[3 * i];
        g[i] = f.rgb[3 * i + 1];
        b[i] = f.rgb[3 * i + 2];
      }
      int colours = 256;
      GifColorType palette[256];
      check(GifQuantizeBuffer(w, h, &colours, r.data(), g.data(), b.data(), indices.data(), palette), gif,
            "quantise");
      ColorMapObject* map = GifMakeMapObject(256, palette);
      GraphicsControlBlock gcb{};
      gcb.DisposalMode = DISPOSE_DO_NOT;
      gcb.DelayTime = delay_cs;
      gcb.TransparentColor = NO_TRANSPARENT_COLOR;
      GifByteType ext[4];
      EGifGCBToExtension(&gcb, ext);
      check(EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, ext), gif, "frame control");
      const int ok = EGifPutImageDesc(gif, 0, 0, w, h, false, map);
      GifFreeMapObject(map);
      check(ok, gif, "frame");
      for (int y = 0; y < h; ++y) check(EGifPutLine(gif, &indices[static_cast<std::size_t>(y) * w], w), gif, "line");
    }
  } catch (...) {
    EGifCloseFile(gif, &error);
    throw;
  }
  if (EGifCloseFile(gif, &error) != GIF_OK) throw std::runtime_error(std::string("GIF close: ") + GifErrorString(error));
  return out;
}

void GifAnimation::write(const std::string& path) const {
  const std::vector<std::uint8_t> bytes = encode();
  writeOutputFile(path, std::string(bytes.begin(), bytes.end()));
}

// --- MP4 through the ffmpeg program ----------------------------------------------------------

namespace {

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

bool ffmpegAvailable() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

bool writeMp4IfFfmpeg(const std::string& path, const std::vector<Image>& frames, double fps) {
  if (frames.empty() || !ffmpegAvailable()) return false;
  const int w = frames[0].width, h = frames[0].height;
  // yuv420p needs even sizes: ffmpeg pads by one pixel when needed
  const std::string tmp = path + ".tmp.mp4";
  const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " + std::to_string(w) + "x" +
                          std::to_string(h) + " -r " + std::to_string(fps) +
                          " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p -movflags +faststart " +
                          shellQuote(tmp);
  FILE* pipe = ::popen(cmd.c_str(), "w");
  if (!pipe) throw std::runtime_error("cannot start ffmpeg");
  bool ok = true;
  for (const Image& f : frames)
    ok = ok && std::fwrite(f.rgb.data(), 1, f.rgb.size(), pipe) == f.rgb.size();
  const int status = ::pclose(pipe);
  if (!ok || status != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("ffmpeg failed to encode " + path);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path);
  }
  return true;
}

GifInfo readGifInfo(const std::string& path) {
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  if (!gif) throw InputError(path + ": not a GIF file (" + GifErrorString(error) + ")");
  GifInfo info;
  if (DGifSlurp(gif) != GIF_OK) {
    DGifCloseFile(gif, &error);
    throw InputError(path + ": corrupt GIF file");
  }
  info.width = gif->SWidth;
  info.height = gif->SHeight;
  info.frames = gif->ImageCount;
  DGifCloseFile(gif, &error);
  return info;
}

}  // namespace rearrange::render
