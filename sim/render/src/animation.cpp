#include "rearrange/render/animation.h"

#include <gif_lib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "rearrange/common/input_error.h"

namespace rearrange::render {
namespace {

// mkstemp beside the target: same directory, so the final rename is atomic.
std::FILE* createTemporary(const std::string& path, std::string& tmp) {
  std::string name = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw InputError(path + ": cannot write: " + std::strerror(errno));
  // mkstemp creates 0600 files; output files are ordinary user files
  ::fchmod(fd, 0644);
  std::FILE* f = ::fdopen(fd, "wb");
  if (!f) {
    const int err = errno;
    ::close(fd);
    ::unlink(name.c_str());
    throw InputError(path + ": cannot write: " + std::strerror(err));
  }
  tmp = name;
  return f;
}

void renameInto(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InputError(path + ": cannot write: " + std::strerror(err));
  }
}

int writeToFile(GifFileType* gif, const GifByteType* data, int length) {
  return static_cast<int>(std::fwrite(data, 1, static_cast<std::size_t>(length), static_cast<std::FILE*>(gif->UserData)));
}

}  // namespace

// --- GIF ---------------------------------------------------------------------------------

struct GifStreamWriter::Encoder {
  std::FILE* file = nullptr;
  GifFileType* gif = nullptr;
  // per-frame scratch, reused: planes for the quantiser and the palette indices
  std::vector<GifByteType> r, g, b, indices;

  // A write failure (disk full) is bad output, not a bug: InputError like writeFileAtomically.
  void check(int ok, const std::string& path, const char* what) const {
    if (ok == GIF_OK) return;
    if (file && std::ferror(file)) throw InputError(path + ": cannot write: " + std::strerror(errno));
    throw std::runtime_error(std::string("GIF encoding failed at ") + what + ": " + GifErrorString(gif ? gif->Error : 0));
  }
};

GifStreamWriter::GifStreamWriter(std::string path, double fps) : path_(std::move(path)), fps_(fps) {
  if (!(fps > 0)) throw std::invalid_argument("GifStreamWriter: frames per second must be positive");
}

GifStreamWriter::~GifStreamWriter() { discard(); }

void GifStreamWriter::discard() {
  if (!enc_) return;
  int error = 0;
  if (enc_->gif) EGifCloseFile(enc_->gif, &error);
  if (enc_->file) std::fclose(enc_->file);
  ::unlink(tmp_.c_str());
  enc_.reset();
}

void GifStreamWriter::open(int w, int h) {
  auto enc = std::make_unique<Encoder>();
  enc->file = createTemporary(path_, tmp_);
  enc_ = std::move(enc);
  int error = 0;
  enc_->gif = EGifOpen(enc_->file, writeToFile, &error);
  if (!enc_->gif) throw std::runtime_error(std::string("EGifOpen: ") + GifErrorString(error));
  width_ = w;
  height_ = h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  enc_->r.resize(n);
  enc_->g.resize(n);
  enc_->b.resize(n);
  enc_->indices.resize(n);
  GifFileType* gif = enc_->gif;
  EGifSetGifVersion(gif, true);
  enc_->check(EGifPutScreenDesc(gif, w, h, 8, 0, nullptr), path_, "screen");
  // loop forever (NETSCAPE2.0 application extension)
  const unsigned char loop[3] = {1, 0, 0};
  enc_->check(EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE), path_, "loop");
  enc_->check(EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0"), path_, "loop");
  enc_->check(EGifPutExtensionBlock(gif, 3, loop), path_, "loop");
  enc_->check(EGifPutExtensionTrailer(gif), path_, "loop");
}

void GifStreamWriter::add(const Image& f) {
  if (f.empty()) throw std::invalid_argument("GifStreamWriter: empty frame");
  if (!enc_) {
    if (frames_ > 0) throw std::logic_error("GifStreamWriter: add after finish");
    try {
      open(f.width, f.height);
    } catch (...) {
      discard();
      throw;
    }
  }
  if (f.width != width_ || f.height != height_)
    throw std::invalid_argument("GifStreamWriter: every frame must have the first frame's size");
  Encoder& e = *enc_;
  try {
    const std::size_t n = e.indices.size();
    for (std::size_t i = 0; i < n; ++i) {
      e.r[i] = f.rgb[3 * i];
      e.g[i] = f.rgb[3 * i + 1];
      e.b[i] = f.rgb[3 * i + 2];
    }
    int colours = 256;
    GifColorType palette[256];
    e.check(GifQuantizeBuffer(width_, height_, &colours, e.r.data(), e.g.data(), e.b.data(), e.indices.data(), palette),
            path_, "quantise");
    ColorMapObject* map = GifMakeMapObject(256, palette);
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.DelayTime = std::max(1, static_cast<int>(std::lround(100.0 / fps_)));
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    EGifGCBToExtension(&gcb, ext);
    const int control = EGifPutExtension(e.gif, GRAPHICS_EXT_FUNC_CODE, 4, ext);
    if (control != GIF_OK) GifFreeMapObject(map);
    e.check(control, path_, "frame control");
    const int ok = EGifPutImageDesc(e.gif, 0, 0, width_, height_, false, map);
    GifFreeMapObject(map);
    e.check(ok, path_, "frame");
    for (int y = 0; y < height_; ++y)
      e.check(EGifPutLine(e.gif, &e.indices[static_cast<std::size_t>(y) * width_], width_), path_, "line");
  } catch (...) {
    // a half-written frame cannot be continued
    discard();
    throw;
  }
  ++frames_;
}

bool GifStreamWriter::finish() {
  if (!enc_) return false;
  int error = 0;
  const int ok = EGifCloseFile(enc_->gif, &error);
  enc_->gif = nullptr;
  const bool flushed = std::fflush(enc_->file) == 0 && !std::ferror(enc_->file);
  const bool closed = std::fclose(enc_->file) == 0;
  enc_->file = nullptr;
  if (ok != GIF_OK || !flushed || !closed) {
    const int err = errno;
    discard();
    throw InputError(path_ + ": cannot write: " + (ok != GIF_OK ? GifErrorString(error) : std::strerror(err)));
  }
  enc_.reset();
  renameInto(tmp_, path_);
  return true;
}

// --- MP4 through the ffmpeg program ----------------------------------------------------------

namespace {

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

Mp4StreamWriter::Mp4StreamWriter(std::string path, double fps)
    : path_(std::move(path)), tmp_(path_ + ".tmp.mp4"), fps_(fps), enabled_(ffmpegAvailable()) {}

Mp4StreamWriter::~Mp4StreamWriter() {
  if (!pipe_) return;
  stop();
  std::remove(tmp_.c_str());
}

void Mp4StreamWriter::stop() {
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  failed_ = failed_ || status != 0;
}

void Mp4StreamWriter::add(const Image& f) {
  if (!enabled_ || failed_) return;
  if (!pipe_) {
    width_ = f.width;
    height_ = f.height;
    // yuv420p needs even sizes: ffmpeg pads by one pixel when needed
    const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " + std::to_string(width_) + "x" +
                            std::to_string(height_) + " -r " + std::to_string(fps_) +
                            " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p "
                            "-movflags +faststart -f mp4 " +
                            shellQuote(tmp_);
    // an ffmpeg that dies early must fail this file, not kill the program on the next write
    std::signal(SIGPIPE, SIG_IGN);
    pipe_ = ::popen(cmd.c_str(), "w");
    if (!pipe_) throw std::runtime_error("cannot start ffmpeg");
  }
  if (f.width != width_ || f.height != height_)
    throw std::invalid_argument("Mp4StreamWriter: every frame must have the first frame's size");
  if (std::fwrite(f.rgb.data(), 1, f.rgb.size(), pipe_) != f.rgb.size()) failed_ = true;
}

bool Mp4StreamWriter::finish() {
  if (!pipe_) {
    if (failed_) throw std::runtime_error("ffmpeg failed to encode " + path_);
    return false;
  }
  stop();
  if (failed_) {
    std::remove(tmp_.c_str());
    throw std::runtime_error("ffmpeg failed to encode " + path_);
  }
  renameInto(tmp_, path_);
  return true;
}

}  // namespace rearrange::render
