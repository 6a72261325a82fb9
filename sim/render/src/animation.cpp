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

#include "rearrange/common/file_io.h"
#include "rearrange/common/input_error.h"

namespace rearrange::render {

// --- GIF ---------------------------------------------------------------------------------

// The file goes through rearrange::OutputFile (file_io.h): a hidden temporary beside the target,
// fsync'ed and renamed at finish; links written through, FIFOs and devices written directly.
struct GifStreamWriter::Encoder {
  std::unique_ptr<OutputFile> out;
  GifFileType* gif = nullptr;
  std::string write_error;  // from the callback: giflib is C, so no exception crosses it
  // per-frame scratch, reused: planes for the quantiser and the palette indices
  std::vector<GifByteType> r, g, b, indices;

  // A write failure (disk full) is bad output, not a bug: InputError like writeOutputFile.
  void check(int ok, const char* what) const {
    if (ok == GIF_OK) return;
    if (!write_error.empty()) throw InputError(write_error);
    throw std::runtime_error(std::string("GIF encoding failed at ") + what + ": " + GifErrorString(gif ? gif->Error : 0));
  }
};

namespace {

int writeToOutput(GifFileType* gif, const GifByteType* data, int length) {
  auto* e = static_cast<GifStreamWriter::Encoder*>(gif->UserData);
  try {
    e->out->write(data, static_cast<std::size_t>(length));
    return length;
  } catch (const InputError& err) {
    e->write_error = err.what();
    return 0;
  }
}

}  // namespace


GifStreamWriter::GifStreamWriter(std::string path, double fps) : path_(std::move(path)), fps_(fps) {
  if (!(fps > 0)) throw std::invalid_argument("GifStreamWriter: frames per second must be positive");
}

GifStreamWriter::~GifStreamWriter() { discard(); }

void GifStreamWriter::discard() {
  if (!enc_) return;
  int error = 0;
  if (enc_->gif) EGifCloseFile(enc_->gif, &error);
  enc_.reset();  // an uncommitted OutputFile removes its temporary file
}

void GifStreamWriter::open(int w, int h) {
  auto enc = std::make_unique<Encoder>();
  enc->out = std::make_unique<OutputFile>(path_);
  enc_ = std::move(enc);
  int error = 0;
  enc_->gif = EGifOpen(enc_.get(), writeToOutput, &error);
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
  enc_->check(EGifPutScreenDesc(gif, w, h, 8, 0, nullptr), "screen");
  // loop forever (NETSCAPE2.0 application extension)
  const unsigned char loop[3] = {1, 0, 0};
  enc_->check(EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE), "loop");
  enc_->check(EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0"), "loop");
  enc_->check(EGifPutExtensionBlock(gif, 3, loop), "loop");
  enc_->check(EGifPutExtensionTrailer(gif), "loop");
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
            "quantise");
    ColorMapObject* map = GifMakeMapObject(256, palette);
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.DelayTime = std::max(1, static_cast<int>(std::lround(100.0 / fps_)));
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    EGifGCBToExtension(&gcb, ext);
    const int control = EGifPutExtension(e.gif, GRAPHICS_EXT_FUNC_CODE, 4, ext);
    if (control != GIF_OK) GifFreeMapObject(map);
    e.check(control, "frame control");
    const int ok = EGifPutImageDesc(e.gif, 0, 0, width_, height_, false, map);
    GifFreeMapObject(map);
    e.check(ok, "frame");
    for (int y = 0; y < height_; ++y)
      e.check(EGifPutLine(e.gif, &e.indices[static_cast<std::size_t>(y) * width_], width_), "line");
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
  if (ok != GIF_OK) {
    const std::string why = enc_->write_error.empty() ? path_ + ": cannot write: " + GifErrorString(error)
                                                      : enc_->write_error;
    discard();
    throw InputError(why);
  }
  enc_->out->commit();
  enc_.reset();
  return true;
}

// --- MP4 through the ffmpeg program ----------------------------------------------------------

namespace {

// Streams `from` into the output `to` and removes `from`.
void copyInto(const std::string& from, const std::string& to) {
  std::FILE* in = std::fopen(from.c_str(), "rb");
  if (!in) throw InputError(to + ": cannot write: " + std::strerror(errno));
  try {
    OutputFile out(to);
    char buf[1 << 16];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, in)) > 0;) out.write(buf, n);
    if (std::ferror(in)) throw InputError(to + ": cannot write: I/O error reading ffmpeg's output");
    out.commit();
  } catch (...) {
    std::fclose(in);
    std::remove(from.c_str());
    throw;
  }
  std::fclose(in);
  std::remove(from.c_str());
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

// ffmpeg writes a hidden temporary beside the target; finish() copies it to the target
// through OutputFile, so the target gets the same treatment as every other output.
Mp4StreamWriter::Mp4StreamWriter(std::string path, double fps)
    : path_(std::move(path)), fps_(fps), enabled_(ffmpegAvailable()) {}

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
    const std::size_t slash = path_.find_last_of('/');
    std::string tmpl = (slash == std::string::npos ? std::string(".") : path_.substr(0, slash)) +
                       "/.rearrange-XXXXXX.mp4";
    const int fd = ::mkstemps(tmpl.data(), 4);
    if (fd < 0) throw InputError(path_ + ": cannot write: " + std::strerror(errno));
    ::close(fd);
    tmp_ = tmpl;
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
  copyInto(tmp_, path_);
  return true;
}

}  // namespace rearrange::render
