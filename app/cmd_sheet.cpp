// faceanim sheet: a labelled contact sheet of every letter shape, of every expression
// at low, middle and full degree, and of expressions while speaking (SMILE, ANGER and
// SURPRISE at full degree on a, o and b), so whoever edits data/letters.toml or
// data/expressions.toml sees the result at a glance.

#include <fmt/format.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "anim/speech.h"
#include "app/commands.h"
#include "app/label_font.h"
#include "app/number_option.h"
#include "app/speech_common.h"
#include "cli/progress.h"
#include "core/error.h"
#include "core/utf8.h"
#include "deform/deform.h"
#include "output/image_writer.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace faceanim::app {
namespace {

/// Expression tiles narrow the portrait's field of view to the face, forehead to chin
/// (~180 mm), so the lids, folds and wrinkles show.
constexpr float kExpressionZoom = 0.67f;
/// The height the expression tiles centre on: between the eyes (y = 0) and the mouth.
constexpr float kFaceCentreYMm = -28.0f;
/// Expressions while speaking: these at full degree on these letters.
constexpr std::array<std::string_view, 3> kSpeakingExpressions{"SMILE", "ANGER", "SURPRISE"};
constexpr std::array<std::string_view, 3> kSpeakingLetters{"a", "o", "b"};
/// The most tiles per row --columns may ask for.
constexpr int kMaxColumns = 64;

struct SheetOptions {
  std::string output;
  std::string face;
  std::string scene;
  std::string letters;
  std::string expressions;
  std::string size = "240x180";
  std::optional<int> spp;
  std::optional<int> threads;
  int columns = 8;
  bool quiet = false;
};

struct Tile {
  core::FaceState state;
  std::string title;     ///< big label, e.g. "b m p" or "SMILE 2"
  std::string subtitle;  ///< small label, e.g. "closed  jaw 1.6°"
  bool letters = true;   ///< letter tiles use the mouth scene, expressions the portrait
};

/// Letters grouped by shape, in the file's shape order: "b m p" → closed.
std::vector<Tile> letterTiles(const SpeechInputs& in) {
  std::vector<Tile> tiles;
  for (size_t s = 0; s < in.letters.shapes().size(); ++s) {
    const anim::MouthShape& shape = in.letters.shapes()[s];
    std::string title;
    for (const auto& [c, entry] : in.letters.letters()) {
      if (entry.shape == static_cast<int>(s)) title += (title.empty() ? "" : " ") + core::toUtf8(c);
    }
    if (static_cast<int>(s) == in.letters.restShape()) title += title.empty() ? "rest" : " / rest";
    if (static_cast<int>(s) == in.letters.shortPauseShape()) title += title.empty() ? ", ; :" : " / , ; :";
    if (static_cast<int>(s) == in.letters.longPauseShape()) title += title.empty() ? ". ? !" : " / . ? !";
    if (title.empty()) title = "(unused)";
    Tile t;
    t.state = anim::combineKey(shape, {}, in.rig);
    t.title = title;
    t.subtitle = fmt::format("{}  jaw {:.1f}°", shape.name, shape.jawDeg);
    tiles.push_back(std::move(t));
  }
  return tiles;
}

/// Every expression at degree 1, the middle and the maximum, over the rest mouth.
std::vector<Tile> expressionTiles(const SpeechInputs& in) {
  std::vector<Tile> tiles;
  const anim::MouthShape& rest = in.letters.shape(in.letters.restShape());
  for (const anim::Expression& e : in.expressions.expressions()) {
    std::vector<int> degrees = {1, (e.degrees + 1) / 2, e.degrees};
    degrees.erase(std::unique(degrees.begin(), degrees.end()), degrees.end());
    for (int d : degrees) {
      Tile t;
      t.state = anim::combineKey(
          rest, anim::sumExpressions(in.expressions, {{e.name, static_cast<double>(d)}}, in.rig), in.rig);
      t.title = fmt::format("{} {}", e.name, d);
      t.subtitle = fmt::format("degree {} of {}", d, e.degrees);
      t.letters = false;
      tiles.push_back(std::move(t));
    }
  }
  return tiles;
}

/// kSpeakingExpressions at full degree on each of kSpeakingLetters (by say's frame rule).
std::vector<Tile> speakingTiles(const SpeechInputs& in) {
  std::vector<Tile> tiles;
  for (std::string_view name : kSpeakingExpressions) {
    const anim::Expression* e = in.expressions.find(name);
    if (e == nullptr) continue;  // a database of the user's own
    const anim::ExpressionSum sum = anim::sumExpressions(in.expressions, {{e->name, static_cast<double>(e->degrees)}}, in.rig);
    for (std::string_view letter : kSpeakingLetters) {
      const anim::MouthShape& shape = letterShapeFor(in.letters, std::string(letter));
      Tile t;
      t.state = anim::combineKey(shape, sum, in.rig);
      t.title = fmt::format("{} {} on {}", e->name, e->degrees, letter);
      t.subtitle = fmt::format("{}  jaw {:.1f}°", shape.name, t.state.jawDeg);
      t.letters = false;
      tiles.push_back(std::move(t));
    }
  }
  return tiles;
}

void runSheet(const SheetOptions& o) {
  cli::Progress progress(cli::Progress::detect(stderr, o.quiet));
  const output::ImageFormat format = output::formatFromPath(o.output);
  (void)format;
  const SpeechInputs in = loadSpeechInputs(o.face, o.letters, o.expressions);
  const render::Size tileSize = render::parseSize(o.size, "--size");
  render::Overrides ov;
  ov.width = tileSize.width;
  ov.height = tileSize.height;
  ov.spp = o.spp;
  ov.threads = o.threads;
  render::Scene letterScene = loadSceneOrDefault(o.scene, "mouth");
  render::Scene exprScene = loadSceneOrDefault(o.scene, "portrait");
  render::applyOverrides(letterScene, ov);
  render::applyOverrides(exprScene, ov);
  if (o.scene.empty()) {
    // The portrait frames head and shoulders for a video; a tile needs the face itself.
    exprScene.camera.fovDeg *= kExpressionZoom;
    exprScene.camera.target.y = kFaceCentreYMm;
    exprScene.camera.position.y = kFaceCentreYMm;
  }

  // Sections, each under a header: the letter shapes; the expressions (a row of three
  // degrees each when the columns allow); the expressions while speaking (a row of three
  // letters each).
  struct Section {
    std::string title;
    std::vector<Tile> tiles;
    int cols;
  };
  const int cols = o.columns;
  const int tripleCols = cols >= 3 ? (cols / 3) * 3 : cols;
  std::vector<Section> sections;
  sections.push_back({"Letter shapes (data/letters.toml)", letterTiles(in), cols});
  sections.push_back({"Expressions at low, middle and full degree (data/expressions.toml)", expressionTiles(in), tripleCols});
  sections.push_back({"Expressions while speaking: full degree on a, o and b", speakingTiles(in), tripleCols});
  const size_t letterCount = sections[0].tiles.size();
  const size_t exprCount = sections[1].tiles.size() + sections[2].tiles.size();

  // Layout: each section's header, then its rows; a caption strip under each tile.
  const int w = tileSize.width;
  const int h = tileSize.height;
  const int captionH = std::max(24, h / 6);
  const int gap = 4;
  const int headerH = captionH;
  auto rowsOf = [](const Section& sec) {
    return (static_cast<int>(sec.tiles.size()) + sec.cols - 1) / sec.cols;
  };
  int sheetH = gap * 2;
  for (const Section& sec : sections) sheetH += headerH + rowsOf(sec) * (h + captionH + gap);
  const int sheetW = cols * (w + gap) + gap;

  OIIO::ImageBuf sheet(OIIO::ImageSpec(sheetW, sheetH, 4, OIIO::TypeDesc::FLOAT));
  const float bg[4] = {0.012f, 0.013f, 0.016f, 1.0f};
  OIIO::ImageBufAlgo::fill(sheet, bg);
  const LabelFont font;
  const std::array<float, 3> white{0.9f, 0.9f, 0.9f};
  const std::array<float, 3> grey{0.35f, 0.37f, 0.4f};
  const int titlePx = std::max(12, captionH * 6 / 10);
  const int subPx = std::max(10, captionH * 4 / 10);

  const deform::Deformer deformer(in.face);
  render::Renderer renderer(in.face, letterScene);
  bool rendererOnLetters = true;
  deform::Pose pose;
  progress.stage(fmt::format("rendering {} tiles of {}x{}", letterCount + exprCount, w, h));
  progress.begin(static_cast<int>(letterCount + exprCount));

  int sectionY = 0;
  for (const Section& sec : sections) {
    font.draw(sheet, gap + 2, sectionY + headerH - headerH / 4, sec.title, titlePx, white);
    for (size_t i = 0; i < sec.tiles.size(); ++i) {
      const Tile& t = sec.tiles[i];
      if (t.letters != rendererOnLetters) {
        renderer.setScene(t.letters ? letterScene : exprScene);
        rendererOnLetters = t.letters;
      }
      deformer.deform(t.state, pose);
      const core::Image img = renderer.render(pose);
      const int k = static_cast<int>(i);
      const int x0 = gap + (k % sec.cols) * (w + gap);
      const int y0 = sectionY + headerH + (k / sec.cols) * (h + captionH + gap);
      // The renderer's premultiplied RGBA, composited over the sheet.
      OIIO::ImageBuf tile(OIIO::ImageSpec(img.width, img.height, 4, OIIO::TypeDesc::FLOAT),
                          const_cast<float*>(img.pixels.data()));
      if (!OIIO::ImageBufAlgo::paste(sheet, x0, y0, 0, 0, tile))
        throw core::InternalError(fmt::format("sheet: cannot paste a tile: {}", sheet.geterror()));
      font.draw(sheet, x0 + 4, y0 + h + titlePx, t.title, titlePx, white);
      font.draw(sheet, x0 + 4 + font.width(t.title, titlePx) + titlePx / 2, y0 + h + titlePx, t.subtitle, subPx,
                grey);
      progress.frameDone();
    }
    sectionY += headerH + rowsOf(sec) * (h + captionH + gap);
  }
  progress.end();

  core::Image out;
  out.resize(sheetW, sheetH);
  if (!sheet.get_pixels(sheet.roi(), OIIO::TypeDesc::FLOAT, out.pixels.data()))
    throw core::InternalError(fmt::format("sheet: cannot read the sheet back: {}", sheet.geterror()));
  output::writeImage(o.output, out, output::WriteOptions{});
  progress.stage(fmt::format("wrote {} ({}x{}, {} letter shapes, {} expression tiles)", o.output, sheetW, sheetH,
                             letterCount, exprCount));
}

}  // namespace

void addSheetCommand(CLI::App& app, int& status) {
  auto opts = std::make_shared<SheetOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sheet", "A labelled contact sheet of every letter shape and every expression (low, middle, full)");
  cmd->add_option("-o,--output", opts->output, "the sheet image (.png or .exr)")->required();
  cmd->add_option("--face", opts->face, "face rig file or folder (default: the bundled face)");
  cmd->add_option("--scene", opts->scene,
                  "scene for every tile (default: scenes/mouth.toml for letters, portrait.toml for expressions)");
  cmd->add_option("--letters", opts->letters, "letter database (default: data/letters.toml)");
  cmd->add_option("--expressions", opts->expressions, "expression database (default: data/expressions.toml)");
  cmd->add_option("--size", opts->size, "size of one tile, WxH (default 240x180)");
  addNumberOption(cmd, "--spp", opts->spp, "samples per pixel, overrides the scene", 1,
                  render::kMaxSpp);
  addNumberOption(cmd, "--threads", opts->threads, "render threads (default: all cores)", 0,
                  render::kMaxThreads);
  addNumberOption(cmd, "--columns", opts->columns, "tiles per row (default 8)", 1, kMaxColumns);
  cmd->add_flag("--quiet", opts->quiet, "no progress output");
  cmd->callback([opts, &status] {
    runSheet(*opts);
    status = 0;
  });
}

}  // namespace faceanim::app
