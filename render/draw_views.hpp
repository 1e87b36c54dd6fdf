#pragma once
// The boundary between the renderer and its OpenGL back end (render/opengl/), a module that
// render_scene loads on its first image, so that programs which draw nothing never load the
// OpenGL driver and its compiler (the larger part of a program's start-up otherwise).

#include "cagebench/render/render.hpp"

#include <cstdint>
#include <vector>

namespace cagebench::render {

inline constexpr int kFontLine = 12;  // stb_easy_font's line height at scale 1

// What one image draws, framed and laid out by render_scene.
struct ViewDrawing {
  const RenderScene* scene = nullptr;
  const RenderOptions* options = nullptr;
  const std::vector<ViewCamera>* cameras = nullptr;  // one per view, in image pixels
  int caption_band = 0;                              // height of the caption band, image pixels
  double text_scale = 1;                             // glyph scale of labels and caption
  double scene_size = 0;  // diagonal of the bounds of everything drawn, world units
};

// The back end's entry point: draws `drawing` into `rgba`, which holds (width * supersample) x
// (height * supersample) RGBA pixels, rows bottom-up. Serialised: safe to call from several
// threads. Throws InputError when the size exceeds the rasteriser's limit, std::runtime_error
// when no off-screen context can be made.
using DrawViewsFunction = void (*)(const ViewDrawing& drawing, std::vector<std::uint8_t>& rgba);

// The module's file name (beside libcagebench_render) and the entry point's symbol in it.
inline constexpr const char* kOpenGlModule = "libcagebench_render_gl.so";
inline constexpr const char* kDrawViewsSymbol = "cagebench_render_draw_views";

}  // namespace cagebench::render
