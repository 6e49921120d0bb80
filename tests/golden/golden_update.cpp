// Regenerates the golden references: faceanim_golden_update <folder>. Run through
// scripts/update-goldens, on purpose, after a change that is meant to alter the images.

#include <exception>
#include <filesystem>
#include <iostream>

#include "output/image_writer.h"
#include "tests/golden/golden_scenes.h"

int main(int argc, char** argv) {
  using namespace faceanim;
  if (argc != 2) {
    std::cerr << "usage: faceanim_golden_update <folder>\n";
    return 1;
  }
  try {
    const std::filesystem::path dir = argv[1];
    for (const golden::GoldenCase& c : golden::goldenCases()) {
      output::WriteOptions options;
      options.alpha = c.transparent;
      // The references are stored compressed hard: they live in git.
      options.pngCompression = 9;
      const std::filesystem::path path = dir / (c.name + ".png");
      output::writeImage(path, golden::renderCase(c), options);
      std::cout << "wrote " << path.string() << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "faceanim_golden_update: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
