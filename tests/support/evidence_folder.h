#pragma once
// Checks of an evidence folder's still images (issue 17): every PNG has one size and none is
// blank.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "rearrange/render/image.h"

namespace rearrange::testing {

// Expects at least `at_least` PNGs in dir, all of one size, each with more than 8 colours (on a
// coarse grid); returns that size.
inline std::pair<int, int> expectEvidenceFramesOfOneSizeNotBlank(const std::string& dir, std::size_t at_least) {
  std::set<std::pair<int, int>> sizes;
  std::size_t pngs = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".png") continue;
    ++pngs;
    const render::Image img = render::readPng(e.path().string());
    sizes.insert({img.width, img.height});
    std::set<std::uint32_t> colours;
    for (int y = 0; y < img.height; y += 4)
      for (int x = 0; x < img.width; x += 4) {
        const render::Rgb c = img.at(x, y);
        colours.insert(c.r | (c.g << 8) | (c.b << 16));
      }
    EXPECT_GT(colours.size(), 8u) << e.path() << " is blank";
  }
  EXPECT_GE(pngs, at_least) << dir;
  EXPECT_EQ(sizes.size(), 1u) << dir << ": PNGs of " << sizes.size() << " sizes";
  return sizes.empty() ? std::pair{0, 0} : *sizes.begin();
}

// Every link and image of dir/index.html names a file of the folder (at least `at_least` of
// them); returns the page.
inline std::string expectIndexLinksExist(const std::string& dir, std::size_t at_least) {
  std::ifstream in(dir + "/index.html");
  EXPECT_TRUE(in.good()) << dir << "/index.html";
  std::ostringstream text;
  text << in.rdbuf();
  const std::string index = text.str();
  const std::regex link("(href|src)=\"([^\"]+)\"");
  std::size_t links = 0;
  for (auto it = std::sregex_iterator(index.begin(), index.end(), link); it != std::sregex_iterator(); ++it) {
    ++links;
    EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/" + (*it)[2].str())) << "index.html links " << (*it)[2].str();
  }
  EXPECT_GE(links, at_least);
  return index;
}

}  // namespace rearrange::testing
