#pragma once
// A GIF read back with giflib, independently of the writers: its size, frames, the sum of their
// delays and the first frame's pixels.
#include <gif_lib.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "rearrange/render/image.h"

namespace rearrange::testing {

struct ReadGif {
  int width = 0, height = 0, frames = 0;
  int duration_cs = 0;  // the sum of every frame's delay [1/100 s]
  std::uintmax_t bytes = 0;
  render::Image first;  // the first frame (with the global or its own palette)
};

inline ReadGif readGifBack(const std::string& path) {
  ReadGif out;
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  EXPECT_NE(gif, nullptr) << path << ": " << GifErrorString(error);
  if (!gif) return out;
  EXPECT_EQ(DGifSlurp(gif), GIF_OK) << path;
  out.width = gif->SWidth;
  out.height = gif->SHeight;
  out.frames = gif->ImageCount;
  for (int i = 0; i < gif->ImageCount; ++i) {
    GraphicsControlBlock gcb{};
    if (DGifSavedExtensionToGCB(gif, i, &gcb) == GIF_OK) out.duration_cs += gcb.DelayTime;
  }
  if (gif->ImageCount > 0) {
    const SavedImage& im = gif->SavedImages[0];
    const ColorMapObject* map = im.ImageDesc.ColorMap ? im.ImageDesc.ColorMap : gif->SColorMap;
    out.first = render::Image(im.ImageDesc.Width, im.ImageDesc.Height);
    for (int y = 0; map && y < im.ImageDesc.Height; ++y)
      for (int x = 0; x < im.ImageDesc.Width; ++x) {
        const GifColorType c = map->Colors[im.RasterBits[y * im.ImageDesc.Width + x]];
        out.first.set(x, y, render::Rgb{c.Red, c.Green, c.Blue});
      }
  }
  DGifCloseFile(gif, &error);
  out.bytes = std::filesystem::file_size(path);
  return out;
}

}  // namespace rearrange::testing
